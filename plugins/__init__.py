"""The plugin API and the built-in planner and perception plugins."""
