# Onboard client (odometry, seamless positioning, DDS link to the shore): built by the odometry and service
# issues. Nothing is built here yet.
