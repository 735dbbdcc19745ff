"""MuJoCo side of pih: physics presets, the robot-agnostic rig, robots, sensors and scene builders (MjSpec)."""
