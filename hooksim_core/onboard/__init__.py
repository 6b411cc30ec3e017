"""The onboard pieces without ROS: the advisor's logic, sea-state sources, the live simulation."""
