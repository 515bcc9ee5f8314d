"""The robot interface, its pybullet implementation and the skills that trees use."""
