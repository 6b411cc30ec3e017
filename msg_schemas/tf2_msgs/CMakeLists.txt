cmake_minimum_required(VERSION 3.22)
# tf2_msgs/msg/TFMessage only, from the upstream Jazzy definition (geometry2, tf2_msgs/msg/TFMessage.msg, text
# unchanged so that its type hash is the official one): no tf2 wheel ships it. The upstream package's other
# interfaces (TF2Error, FrameGraph, LookupTransform) are not needed here.
# C and C++ are enabled: rosidl generates and compiles C and C++ type support.
project(tf2_msgs C CXX)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
