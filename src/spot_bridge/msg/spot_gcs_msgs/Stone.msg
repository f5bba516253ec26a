# One convex stepping stone: a horizontal polygon (CCW, world frame, z = the stone's top) at
# height z. Its index in SteppingStones.stones is the stone id used by plans.
string name
float64 z
geometry_msgs/Point[] polygon
