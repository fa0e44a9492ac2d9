cones_left:
- [0.0, 2.0]
- [5.0, 2.0]
- [10.0, 2.5]
cones_right:
- [0.0, -2.0]
- [5.0, -2.0]
- [10.0, -1.5]
cones_orange_big:
- [0.5, 2.2]
- [0.5, -2.2]
starting_pose_front_wing: [-1.0, 0.0, 0.0]
tk_device:
- [0.5, 3.0]
- [0.5, -3.0]
