# One stance of the two front feet (vigir StepPlan / spot_msgs FootState are the models):
# positions (world, z = the stone's top) and the ids (index in SteppingStones.stones) and names
# of the stones they stand on. moved: "none" (the start), "left" or "right".
string moved
geometry_msgs/Point left
geometry_msgs/Point right
int32 left_stone
int32 right_stone
string left_stone_name
string right_stone_name
