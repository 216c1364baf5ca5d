# ROS 1 bags: the bag reader against the folder reader (identical streams),
# the folder -> bag tool, bad bags; with DDS, lmsckf_replay publishing a bag.
lmsckf_gtest(NAME test_dataset_bag SOURCES test_rosbag_source.cpp DEPS lmsckf_dataset_bag lmsckf_synth)
if(TARGET lmsckf_folder_to_bag)
  add_dependencies(test_dataset_bag lmsckf_folder_to_bag)
endif()
if(LMSCKF_BUILD_DDS AND TARGET lmsckf_dds)
  lmsckf_gtest(NAME test_replay_bag SOURCES test_replay_bag.cpp DEPS lmsckf_dds lmsckf_dataset_bag
    TIMEOUT 120 LABELS dds)
  foreach(_t lmsckf_replay lmsckf_folder_to_bag)
    if(TARGET ${_t})
      add_dependencies(test_replay_bag ${_t})
    endif()
  endforeach()
endif()
