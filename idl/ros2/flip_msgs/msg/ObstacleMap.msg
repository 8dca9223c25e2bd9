# The obstacle map as an OctoMap binary tree (the bytes of a .bt file), published once by flip_world
# on rt/flip/map (/flip/map): reliable, transient local (subscribe with durability transient_local).
# Frame: world, metres, z up. Wire twin of idl/flip_msgs/ObstacleMap.idl.
uint32 version              # +1 when the world replaces the map (starts at 1)
uint64 seed                 # generator seed (0 when loaded from a file)
float64 resolution          # m, octree leaf size
float64[3] bounds_min       # m: lower corner of the mapped box
float64[3] bounds_max       # m: upper corner
string source               # "generated:<kind>" or the .bt file name
int64 wall_stamp_ns         # ns since the Unix epoch at publish
uint8[] octomap_binary      # octomap::OcTree::writeBinary output
