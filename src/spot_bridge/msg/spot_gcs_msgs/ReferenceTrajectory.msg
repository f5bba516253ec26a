# The reference a joint-level tracker follows (spot_control::JointTrajectory): N knots at
# times t (s); q and v are N x 12 row-major in joint_names order; base is empty or N poses of
# the body in the world; contact_force is empty or N x 4 x 3 (N, force on each foot, world);
# in_contact is empty or N x 4; footholds in time order; final_feet empty or 4 points.
std_msgs/Header header
string[] joint_names
float64[] t
float64[] q
float64[] v
geometry_msgs/Pose[] base
float64[] contact_force
bool[] in_contact
PlannedFoothold[] footholds
geometry_msgs/Point[] final_feet
