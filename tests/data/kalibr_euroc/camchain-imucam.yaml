# Kalibr camchain-imucam.yaml of the EuRoC VI-sensor (V1_01's sensor.yaml files in
# tests/data/euroc_v101_excerpt): T_cam_imu = [R^T, -R^T t] of each camera's T_BS (the IMU
# is EuRoC's body frame), T_cn_cnm1 = T_cam1_imu * T_cam0_imu^-1, printed with 17 digits
# (Python repr); the rest copied. See tests/data/README.md.
cam0:
  T_cam_imu:
  - [0.0148655429818, 0.999557249008, -0.0257744366974, 0.06522290953550845]
  - [-0.999880929698, 0.0149672133247, 0.00375618835797, -0.020706385492708257]
  - [0.00414029679422, 0.025715529948, 0.999660727178, -0.008054602460028365]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [1]
  camera_model: pinhole
  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
  distortion_model: radtan
  intrinsics: [458.654, 457.296, 367.215, 248.375]
  resolution: [752, 480]
  rostopic: /cam0/image_raw
  timeshift_cam_imu: 0.0
cam1:
  T_cam_imu:
  - [0.0125552670891, 0.999598781151, -0.0253898008918, -0.04490198068248875]
  - [-0.999755099723, 0.0130119051815, 0.0179005838253, -0.020569771258913138]
  - [0.0182237714554, 0.0251588363115, 0.999517347078, -0.008638135126030141]
  - [0.0, 0.0, 0.0, 1.0]
  T_cn_cnm1:
  - [0.9999972564774497, 0.0023120671924201593, 0.00037600810235099286, -0.11007380812711662]
  - [-0.0023171357232846185, 0.9998980485065276, 0.01408983584669731, 0.0003991215470032193]
  - [-0.000343393120588828, -0.014090668452670353, 0.9999006626381794, -0.0008537025033523221]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0]
  camera_model: pinhole
  distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05]
  distortion_model: radtan
  intrinsics: [457.587, 456.134, 379.999, 255.238]
  resolution: [752, 480]
  rostopic: /cam1/image_raw
  timeshift_cam_imu: 0.0
