"""The robot interface, its pybullet implementation and the skills that trees use.

Start with :class:`agr.robot.robot.Robot`: it loads the mobile manipulator (a holonomic
base with a mast camera and a Franka Panda arm, ``worlds/assets/mobile_panda``) into a
scene and makes the skills::

    robot = Robot(scene)                  # start pose, base limits, faults: from the world
    skill = robot.bring("yellow")         # or navigate_to(Pose2D), pick_box(part),
    outcome = run_skill(skill, clock)     #    place_box(part), look_at((x, y, z))

Every skill is non-blocking (``start()``, then ``step(now)`` after each physics step,
``cancel()``) and ends with an :class:`~agr.robot.outcome.Outcome`: succeeded, or failed
with a :class:`~agr.robot.outcome.FailureReason`, and its duration in simulated seconds.

Modules, one job each: ``model`` (URDF, joints, limits), ``base_planner`` (OMPL SE(2)),
``arm_planner`` (OMPL joint space) with ``collision`` (pybullet checks), ``trajectory``
(ruckig timing), ``grasp`` (where a box is held), ``gripper`` (fingers, attachment),
``faults`` (seeded fault injection), ``skills/`` (the behaviours), ``interface`` (what
the robot needs from a scene).
"""
