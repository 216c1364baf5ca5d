#include "dataset/sequence_source.h"

namespace lmsckf {
namespace {

class EurocFolderPlayer : public SequencePlayer {
 public:
  EurocFolderPlayer(const EurocDataset& dataset, const Options& options) : player_(dataset, options) {}
  bool next(Event& out) override { return player_.next(out); }
  size_t framesTotal() const override { return player_.framesTotal(); }
  size_t framesDone() const override { return player_.framesDone(); }

 private:
  EurocPlayer player_;
};

}  // namespace

EurocFolderSource::EurocFolderSource(const std::string& dir) : dir_(dir), dataset_(EurocDataset::open(dir)) {
  for (const auto& p : dataset_.stereoPairs()) frame_stamps_ns_.push_back(p.t_ns);
}

std::unique_ptr<SequencePlayer> EurocFolderSource::play(const SequencePlayer::Options& options) const {
  return std::make_unique<EurocFolderPlayer>(dataset_, options);
}

}  // namespace lmsckf
