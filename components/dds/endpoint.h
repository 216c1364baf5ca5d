#pragma once
// Typed writer/reader helpers. Matching and acknowledgment waits use
// condition variables with timeouts (never sleeps). A Reader delivers each
// sample to a callback on Fast DDS' listener thread; callers that need to
// decouple (components) push into their own queue there.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <string>

#include "dds/messages.h"
#include "dds/participant.h"
#include "dds/qos.h"

namespace lmsckf::dds {

/// Counts matched peers and lets a thread wait for a number of them.
class MatchCounter {
 public:
  void update(int current_count) {
    {
      std::lock_guard<std::mutex> lock(m_);
      matched_ = current_count;
    }
    cv_.notify_all();
  }
  int matched() const {
    std::lock_guard<std::mutex> lock(m_);
    return matched_;
  }
  bool waitFor(int n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, timeout, [&] { return matched_ >= n; });
  }

 private:
  mutable std::mutex m_;
  std::condition_variable cv_;
  int matched_ = 0;
};

template <typename Msg>
class Writer {
 public:
  Writer(Participant& participant, const std::string& dds_topic, const StreamQos& qos)
      : participant_(participant), topic_name_(dds_topic) {
    fdds::TypeSupport type(new typename MsgTraits<Msg>::PubSubType());
    fdds::Topic* topic = participant.topic(dds_topic, type);
    fdds::StatusMask mask = fdds::StatusMask::publication_matched();
    mask << fdds::StatusMask::offered_incompatible_qos();
    writer_ = participant.publisher()->create_datawriter(topic, writerQos(qos), &listener_, mask);
    if (writer_ == nullptr) throw std::runtime_error("cannot create DDS writer on " + dds_topic);
  }
  ~Writer() { participant_.publisher()->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// False when Fast DDS refused the sample (logged once per topic).
  bool write(const Msg& msg) {
    const bool ok = writer_->write(const_cast<Msg*>(&msg));
    if (ok) ++written_;
    return ok;
  }
  int matched() const { return listener_.counter.matched(); }
  bool waitForMatched(int n, std::chrono::milliseconds timeout) { return listener_.counter.waitFor(n, timeout); }
  /// Reliable writers: true when every matched reader acknowledged everything.
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) {
    eprosima::fastrtps::Duration_t d(static_cast<double>(timeout.count()) * 1e-3);
    return writer_->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
  }
  uint64_t written() const { return written_; }
  const std::string& topicName() const { return topic_name_; }

 private:
  struct Listener : fdds::DataWriterListener {
    void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
      counter.update(s.current_count);
    }
    void on_offered_incompatible_qos(fdds::DataWriter* w, const fdds::OfferedIncompatibleQosStatus& s) override {
      std::cerr << "[dds] writer " << w->get_topic()->get_name() << ": a reader requested incompatible QoS (policy id "
                << s.last_policy_id << "; a BEST_EFFORT writer cannot serve a RELIABLE reader)\n";
    }
    MatchCounter counter;
  };
  Participant& participant_;
  std::string topic_name_;
  Listener listener_;
  fdds::DataWriter* writer_ = nullptr;
  std::atomic<uint64_t> written_{0};
};

template <typename Msg>
class Reader {
 public:
  using Callback = std::function<void(const Msg&, const fdds::SampleInfo&)>;

  Reader(Participant& participant, const std::string& dds_topic, const StreamQos& qos, Callback callback)
      : participant_(participant), topic_name_(dds_topic) {
    listener_.callback = std::move(callback);
    fdds::TypeSupport type(new typename MsgTraits<Msg>::PubSubType());
    fdds::Topic* topic = participant.topic(dds_topic, type);
    fdds::StatusMask mask = fdds::StatusMask::data_available();
    mask << fdds::StatusMask::subscription_matched() << fdds::StatusMask::sample_lost()
         << fdds::StatusMask::requested_incompatible_qos();
    reader_ = participant.subscriber()->create_datareader(topic, readerQos(qos), &listener_, mask);
    if (reader_ == nullptr) throw std::runtime_error("cannot create DDS reader on " + dds_topic);
  }
  ~Reader() {
    // Deleting the reader first stops callbacks before the listener dies.
    participant_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matched() const { return listener_.counter.matched(); }
  bool waitForMatched(int n, std::chrono::milliseconds timeout) { return listener_.counter.waitFor(n, timeout); }
  uint64_t received() const { return listener_.received; }
  /// Samples the middleware reports lost (best-effort gaps).
  uint64_t lost() const { return listener_.lost; }
  /// Samples whose callback threw (bad content).
  uint64_t rejected() const { return listener_.rejected; }
  const std::string& topicName() const { return topic_name_; }

 private:
  struct Listener : fdds::DataReaderListener {
    void on_data_available(fdds::DataReader* reader) override {
      fdds::SampleInfo info;
      while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        ++received;
        // An exception must not unwind into Fast DDS' thread (terminate):
        // report it and drop the sample.
        try {
          if (callback) callback(msg, info);
        } catch (const std::exception& e) {
          ++rejected;
          std::cerr << "[dds] " << reader->get_topicdescription()->get_name() << ": sample dropped: " << e.what()
                    << "\n";
        }
      }
    }
    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
      counter.update(s.current_count);
    }
    void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override { lost = s.total_count; }
    void on_requested_incompatible_qos(fdds::DataReader* r, const fdds::RequestedIncompatibleQosStatus& s) override {
      std::cerr << "[dds] reader " << r->get_topicdescription()->get_name()
                << ": a writer offers incompatible QoS (policy id " << s.last_policy_id
                << "; a BEST_EFFORT writer cannot serve a RELIABLE reader)\n";
    }
    Callback callback;
    Msg msg;  // reused: no allocation per sample once the sequence capacity is reached
    MatchCounter counter;
    std::atomic<uint64_t> received{0};
    std::atomic<uint64_t> lost{0};
    std::atomic<uint64_t> rejected{0};
  };
  Participant& participant_;
  std::string topic_name_;
  Listener listener_;
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace lmsckf::dds
