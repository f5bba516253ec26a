# A footstep plan of the GCS planner. status: "optimal", "feasible" (a plan exists) or the
# planner's failure ("infeasible", "time_limit", ...: then steps is empty). cost, lower_bound
# and gap (relative, (cost - lower_bound) / cost) are the planner's. steps[0] is the start.
std_msgs/Header header
string status
float64 cost
float64 lower_bound
float64 gap
Footstep[] steps
