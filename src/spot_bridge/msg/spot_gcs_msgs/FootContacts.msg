# The robot's foot contact switches, in the order of name (front_left, front_right, rear_left,
# rear_right). header.stamp is the sample's robot time (the same as the joint states' and the
# IMU's of that sample).
std_msgs/Header header
string[] name
bool[] contact
