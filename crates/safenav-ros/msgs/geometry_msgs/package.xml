<?xml version="1.0"?>
<!-- Minimal manifest so roslibrust's code generator finds the package; the .msg files beside it
     are copied unchanged from Debian's /usr/share/geometry_msgs/msg/ (BSD-3-Clause, see ../LICENSE). -->
<package format="2">
  <name>geometry_msgs</name>
  <version>0.0.0</version>
  <description>Vendored subset of the ROS geometry_msgs message definitions used by safenav-ros.</description>
  <maintainer email="none@example.invalid">safenav</maintainer>
  <license>BSD</license>
</package>
