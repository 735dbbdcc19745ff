"""MuJoCo side of pih: physics presets, scene builders (MjSpec), the robot rig and its wrist sensor."""
