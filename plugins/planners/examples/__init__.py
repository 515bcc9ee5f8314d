"""Example planner plugins, written by following the README (the tests keep them working)."""
