# A library of its own (not in core/dataset) so that only the tools that read or write bags link rosbag_storage
# and its Boost/ROS libraries; core/dataset stays OpenCV-only. Transport-free like all of core/.
lmsckf_core_library(NAME dataset_bag DEPS lmsckf_dataset lmsckf::rosbag)
