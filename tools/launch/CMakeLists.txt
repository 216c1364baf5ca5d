lmsckf_executable(NAME lmsckf_launch SOURCES main.cpp launch_graph.cpp DEPS lmsckf_common Threads::Threads)
