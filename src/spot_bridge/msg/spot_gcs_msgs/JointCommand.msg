# A joint-level command shaped like Spot's joint control API: per joint (name in the URDF's
# spot_ros2 naming) a position, velocity and feed-forward torque target with its own gains.
# The servo applies tau = k_q_p (position - q) + k_qd_p (velocity - qd) + effort, clamped to
# the joint's torque limit. All arrays have one entry per name; header.stamp is the robot time
# of the sensor sample the command answers.
std_msgs/Header header
string[] name
float64[] position
float64[] velocity
float64[] effort
float64[] k_q_p
float64[] k_qd_p
