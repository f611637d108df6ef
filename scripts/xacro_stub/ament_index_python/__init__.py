"""Stand-in for ROS 2's ament_index_python, for running PyPI xacro without ROS."""
