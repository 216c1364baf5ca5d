#include "track/phase_birth.h"

#include <algorithm>
#include <cmath>

#include "track/grid_detector.h"
#include "track/patch_ncc.h"

namespace lmsckf::track {

BirthPhase::BirthPhase(const StereoCalibration& calibration, const TrackerConfig& config)
    : model0_(calibration.cam0.model), config_(config), detect_config_(config) {}

int BirthPhase::fastThreshold(double noise_sigma0) const {
  if (!(config_.fast_noise_factor > 0.0)) return config_.fast_threshold;
  const int t = int(std::lround(config_.fast_noise_factor * std::max(0.0, noise_sigma0)));
  return std::clamp(t, config_.fast_threshold_min, config_.fast_threshold);
}

int BirthPhase::retryThreshold(double noise_sigma0) const {
  if (!(config_.fast_retry_noise_factor > 0.0) || !(noise_sigma0 > 0.0)) return 0;
  const int hi = detect_config_.fast_threshold - 1;
  if (hi < config_.fast_threshold_min) return 0;
  const int t = int(std::lround(config_.fast_retry_noise_factor * noise_sigma0));
  return std::clamp(t, config_.fast_threshold_min, hi);
}

void BirthPhase::prune(FrameContext& ctx) const {
  std::vector<Track>& tracks = ctx.tracks;
  if (config_.max_track_age > 0) {
    const size_t before = tracks.size();
    tracks.erase(std::remove_if(tracks.begin(), tracks.end(),
                                [&](const Track& t) { return int(t.age) >= config_.max_track_age; }),
                 tracks.end());
    ctx.stats.expired_age = int(before - tracks.size());
  }
  const GridLayout grid(model0_.width(), model0_.height(), config_.grid_rows, config_.grid_cols);
  std::vector<std::vector<size_t>> cells(size_t(grid.cells()));
  for (size_t i = 0; i < tracks.size(); ++i) cells[size_t(grid.cellOf(tracks[i].uv0))].push_back(i);
  std::vector<uint8_t> drop(tracks.size(), 0);
  for (auto& c : cells) {
    if (int(c.size()) <= config_.grid_max_per_cell) continue;
    std::stable_sort(c.begin(), c.end(), [&](size_t a, size_t b) { return tracks[a].age > tracks[b].age; });
    for (size_t k = size_t(config_.grid_max_per_cell); k < c.size(); ++k) drop[c[k]] = 1;
  }
  std::vector<Track> kept;
  kept.reserve(tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i)
    if (!drop[i]) kept.push_back(tracks[i]);
  if (int(kept.size()) > config_.max_features) {
    std::stable_sort(kept.begin(), kept.end(), [](const Track& a, const Track& b) { return a.age > b.age; });
    kept.resize(size_t(config_.max_features));
  }
  ctx.stats.pruned_grid = int(tracks.size() - kept.size());
  tracks.swap(kept);
}

void BirthPhase::detect(FrameContext& ctx) {
  std::vector<Track>& tracks = ctx.tracks;
  std::vector<cv::Point2f> existing(tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i) existing[i] = tracks[i].uv0;
  std::vector<cv::Point2f> blocked;
  blocked_.erase(std::remove_if(blocked_.begin(), blocked_.end(),
                                [&](const auto& b) {
                                  return b.second + uint64_t(config_.detect_block_frames) <= ctx.frame_index;
                                }),
                 blocked_.end());
  for (const auto& b : blocked_) blocked.push_back(b.first);
  detect_config_.fast_threshold = fastThreshold(ctx.noise_sigma0);
  const std::vector<cv::Point2f> pts =
      detectInGrid(ctx.image0, existing, detect_config_, nullptr, blocked, retryThreshold(ctx.noise_sigma0));
  ctx.stats.detected = int(pts.size());
  const int r = config_.patch_window_px / 2, side = 2 * r + 1;
  const double noise_var0 = ctx.noise_var0;
  const bool keep_birth_patch = config_.birth_min_zncc > 0.0 || config_.birth_align;
  const bool check_signal = config_.new_min_signal_share > 0.0 && noise_var0 > 0.0;
  for (const cv::Point2f& p : pts) {
    Track t;
    t.age = 1;
    t.uv0 = p;
    t.xy0 = model0_.pixelToNormalized(toEigen(p));
    if (keep_birth_patch || check_signal) {
      auto patch = std::make_shared<BirthPatch>();
      patch->values.resize(size_t(side) * size_t(side));
      patch->noise_var = noise_var0 * bilinearNoiseGain(p);
      if (samplePatch(ctx.image0, p, r, patch->values.data())) {
        // A corner whose patch is mostly noise (a dark or enhanced-dark
        // frame) cannot be matched reliably in cam1 or followed: not born.
        if (check_signal) {
          const double var = patchVariance(patch->values.data(), side * side);
          if (!(var > 0.0 && 1.0 - patch->noise_var / var >= config_.new_min_signal_share)) {
            ++ctx.stats.rejected_noisy_new;
            continue;
          }
        }
        if (keep_birth_patch) t.birth_patch = std::move(patch);
      }
    }
    tracks.push_back(t);
  }
}

void BirthPhase::alignTemplates(FrameContext& ctx) const {
  if (!config_.birth_align) return;
  const int r = config_.patch_window_px / 2;
  for (Track& t : ctx.tracks) {
    if (t.id != 0 || !t.birth_patch) continue;
    auto patch = std::make_shared<BirthPatch>(*t.birth_patch);
    patch->has_align = makeAlignTemplate(ctx.image0, t.uv0, r, patch->align);
    t.birth_patch = std::move(patch);
  }
}

void BirthPhase::block(const FrameContext& ctx) {
  if (config_.detect_block_frames <= 0) return;
  for (const cv::Point2f& p : ctx.unmatched_new) blocked_.emplace_back(p, ctx.frame_index);
}

}  // namespace lmsckf::track
