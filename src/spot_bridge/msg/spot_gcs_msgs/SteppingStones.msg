# The terrain: the stones, where the two front feet start and the goal region (CCW, convex).
std_msgs/Header header
Stone[] stones
geometry_msgs/Point start_left
geometry_msgs/Point start_right
geometry_msgs/Point[] goal
# A course that turns: its centreline (terrain_io's Terrain::centerline; z unused), or empty.
geometry_msgs/Point[] centerline
