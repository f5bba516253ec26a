# A foot that should land: the swing of leg (front_left, front_right, rear_left, rear_right)
# ends at touchdown_time (s, reference time) on contact (world).
string leg
float64 touchdown_time
geometry_msgs/Point contact
int32 stance_index
