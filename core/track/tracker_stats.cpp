#include "track/tracker_stats.h"

#include <sstream>

namespace lmsckf::track {

std::string TrackerStats::csvHeader() {
  return "t_ns,frame,has_cam1,prior_used,imu_gap,prior_rotation_deg,tracks_in,tracked,lost_klt,"
         "rejected_forward_backward,rejected_ransac_cam0,rejected_ransac_cam1,pruned_grid,expired_age,"
         "prediction_error_px_median,detected,new_features,stereo_attempted,stereo_matched,stereo_lost_klt,"
         "rejected_epipolar,rejected_depth,rejected_ambiguous,stereo_epipolar_px_median,features_out,features_out_"
         "stereo,time_ms,"
         "time_pyramid_ms,time_temporal_ms,time_detect_ms,time_stereo_ms,rejected_zncc_temporal,gain_compensated,"
         "rejected_zncc_stereo,noise_sigma_cam0,noise_sigma_cam1,rejected_birth_drift,birth_drift_px_median,rejected_"
         "noisy_new,time_landmark_ms,landmark_pose_trusted,landmark_count,landmark_residual_px_median,"
         "rejected_landmark_cam0,rejected_landmark_cam1,rejected_gradient_stereo,rejected_stereo_search,noise_sigma_"
         "patch";
}

std::string TrackerStats::csvRow() const {
  std::ostringstream os;
  os.precision(6);
  os << t_ns << ',' << frame_index << ',' << int(has_cam1) << ',' << int(prior_used) << ',' << int(imu_gap) << ','
     << prior_rotation_deg << ',' << tracks_in << ',' << tracked << ',' << lost_klt << ',' << rejected_forward_backward
     << ',' << rejected_ransac_cam0 << ',' << rejected_ransac_cam1 << ',' << pruned_grid << ',' << expired_age << ','
     << prediction_error_px_median << ',' << detected << ',' << new_features << ',' << stereo_attempted << ','
     << stereo_matched << ',' << stereo_lost_klt << ',' << rejected_epipolar << ',' << rejected_depth << ','
     << rejected_ambiguous << ',' << stereo_epipolar_px_median << ',' << features_out << ',' << features_out_stereo
     << ',' << time_ms << ',' << time_pyramid_ms << ',' << time_temporal_ms << ',' << time_detect_ms << ','
     << time_stereo_ms << ',' << rejected_zncc_temporal << ',' << int(gain_compensated) << ',' << rejected_zncc_stereo
     << ',' << noise_sigma_cam0 << ',' << noise_sigma_cam1 << ',' << rejected_birth_drift << ','
     << birth_drift_px_median << ',' << rejected_noisy_new << ',' << time_landmark_ms << ','
     << int(landmark_pose_trusted) << ',' << landmark_count << ',' << landmark_residual_px_median << ','
     << rejected_landmark_cam0 << ',' << rejected_landmark_cam1 << ',' << rejected_gradient_stereo << ','
     << rejected_stereo_search << ',' << noise_sigma_patch;
  return os.str();
}

}  // namespace lmsckf::track
