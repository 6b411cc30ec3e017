"""The ROS 2 nodes: thin adapters from parameters and messages to hooksim_core and back."""
