# The referee's record of a simulated run (spot_robot_node, latched, published once when the run
# ends): the ground-truth log as spot_sim writes sim.csv (one row per log sample, 100 Hz: the
# true base pose, joints, torques, feet, contact forces, the reference and the controller's
# estimate) and spot_sim's summary (sim_summary.json: outcome, footholds, options). With the
# terrain and the plan of the same recording it is everything a run folder's replay needs
# (spot_mcap_replay). header.stamp is the robot time of the run's end.
std_msgs/Header header
string[] columns
uint32 rows
# rows x columns, row-major
float64[] values
# sim_summary.json's text
string summary_json
