msckf:
  max_cam_states: -3
