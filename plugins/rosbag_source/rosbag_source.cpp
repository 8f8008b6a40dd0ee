#include "rosbag_source.hpp"

#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <ros/serialization.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "bag_format_check.hpp"
#include "bag_kind.hpp"
#include "kestrel/error.hpp"
#include "ros_messages.hpp"
#include "ros_streams.hpp"

namespace kestrel::rosbag_source {

namespace {

using ros_common::Join;
using ros_common::StripSlash;

/// Reads every message of the bag in a child process before the source
/// opens it: librosbag trusts its input, and corrupted bytes crashed it (a
/// SEGV in Bag::readHeaderFromBuffer, a heap overflow in ros::Header::parse
/// under Bag::open). CheckBagFormat() checks the record structure of the
/// whole bag, but not inside compressed chunks; for a bag that has them, this
/// runs as well. In a child, a crash is an error naming the file. An
/// exception in the child is left to the source's own open and reads, which
/// report it with their context.
void ProbeBag(const std::string& path) {
  int fds[2];
  if (pipe(fds) != 0) return;  // cannot probe: the source reads as before
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return;
  }
  if (pid == 0) {  // the child: no destructors, no atexit handlers, no stdio flush (_exit)
    close(fds[0]);
    int code = 0;
    std::error_code ec;
    const auto file_bytes = std::filesystem::file_size(path, ec);
    try {
      rosbag::Bag bag;
      bag.open(path, rosbag::bagmode::Read);
      rosbag::View view(bag);
      std::vector<std::uint8_t> buf;
      for (const rosbag::MessageInstance& m : view) {
        if (!ec && m.size() > file_bytes) _exit(4);  // a damaged length: no message is larger than its bag
        buf.resize(m.size());
        ros::serialization::OStream out(buf.data(), static_cast<std::uint32_t>(buf.size()));
        m.write(out);
      }
    } catch (...) {
      code = 2;
    }
    const char ok = code == 0 ? 'y' : 'e';
    if (write(fds[1], &ok, 1) < 0) code = 3;
    _exit(code);
  }
  close(fds[1]);
  char answer = 0;
  while (read(fds[0], &answer, 1) < 0 && errno == EINTR) {
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw DataError(path + ": a corrupt ROS bag: reading it crashes librosbag (signal " +
                    std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status)) +
                    " in a check process); its bytes are damaged");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 4)
    throw DataError(path + ": a corrupt ROS bag: a message claims more bytes than the whole file; its bytes are damaged");
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 2)
    throw DataError(path + ": a corrupt ROS bag: reading it fails in librosbag (exit status " +
                    std::to_string(WEXITSTATUS(status)) + " of a check process); its bytes are damaged");
}


/// The frame of a topic's first message ("" when it has none or cannot be decoded:
/// the run then names the message), so that the engine can check it at set-up.
std::string FirstFrameId(rosbag::Bag& bag, const std::string& topic, const Conversion& conv) {
  try {
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    auto it = view.begin();
    if (it == view.end() || it->getDataType() != conv.ros_type) return "";
    return conv.decode(*it).frame_id;
  } catch (const std::exception&) {
    return "";
  }
}

}  // namespace

struct RosbagSource::Impl {
  std::string path;
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  bool started = false;
  long read = 0;  ///< messages read from the bag (all topics)
  std::unique_ptr<ros_common::StreamMerger> merger;

  /// Reads and converts the next bag message; false at the end of the bag.
  bool ReadOne() {
    try {
      if (!started) {
        it = view->begin();
        started = true;
      } else {
        ++it;
      }
      if (it == view->end()) return false;
    } catch (const std::exception& e) {
      throw DataError(path + ": cannot read the bag after " + std::to_string(read) + " messages: " + e.what());
    }
    ++read;
    const rosbag::MessageInstance& mi = *it;
    std::vector<ros_common::Stream>* streams = merger->StreamsOf(mi.getTopic());
    if (!streams) return true;  // the query selects configured topics only
    const ros::Time& rt = mi.getTime();
    for (ros_common::Stream& s : *streams)
      merger->Take(s, FromRosTime(rt.sec, rt.nsec), [&] {
        if (mi.getDataType() != s.ros_type)
          merger->Fail(s, "message type is " + mi.getDataType() + ", the topic was configured as " + s.ros_type);
        return static_cast<const Conversion*>(s.conv)->decode(mi);
      });
    return true;
  }
};

RosbagSource::RosbagSource(const SourceSetup& setup) : impl_(std::make_unique<Impl>()) {
  const Params& p = setup.params;
  Impl& I = *impl_;
  const std::filesystem::path file = std::filesystem::path(p.String("file")).lexically_normal();
  I.path = file.string();
  I.merger = std::make_unique<ros_common::StreamMerger>(I.path, ros_common::ReorderWindow(p));
  if (p.Map("topics").empty()) p.Fail("topics", "expected at least one topic: {<topic>: {type: <kestrel type>}}");
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) p.Fail("file", "file not found: " + I.path);
  if (const auto kind = ros_common::DetectBagKind(I.path);
      kind == ros_common::BagKind::kRos2Folder || kind == ros_common::BagKind::kMcap ||
      kind == ros_common::BagKind::kSqlite)
    p.Fail("file", I.path + " is " + ros_common::Describe(kind) +
                       ", not a ROS1 bag: the `rosbag` source reads ROS1 bags; use `source: rosbag2` for ROS 2 bags");
  if (!std::filesystem::is_regular_file(file, ec)) p.Fail("file", "not a file: " + I.path);
  // The record structure first (every length and offset librosbag would trust);
  // the chunks this walk cannot see into (compressed) are read once in a child.
  if (CheckBagFormat(I.path).compressed_chunks > 0) ProbeBag(I.path);
  try {
    I.bag.open(I.path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw DataError(I.path + ": not a readable ROS bag (truncated, unindexed or not a bag): " + e.what());
  }

  // What the bag holds: topic -> ROS types (and md5sums), message counts.
  std::map<std::string, ros_common::BagTopic> in_bag;
  try {
    rosbag::View all(I.bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) in_bag[c->topic].types.insert({c->datatype, c->md5sum});
    for (auto& [topic, bt] : in_bag) bt.count = rosbag::View(I.bag, rosbag::TopicQuery(topic)).size();
  } catch (const std::exception& e) {
    throw DataError(I.path + ": cannot read the bag's index: " + e.what());
  }
  ros_common::StreamSetup how;
  how.check_version = [](const ros_common::ConversionInfo& conv, const std::string& md5) -> std::string {
    const std::string mine = static_cast<const Conversion&>(conv).version();
    if (md5 == "*" || md5 == mine) return "";
    return " with md5sum " + md5 + ", but this build's " + conv.ros_type + " definition has md5sum " + mine +
           " (a different message definition)";
  };
  how.first_frame_id = [&](const std::string& topic, const ros_common::ConversionInfo& conv) {
    return FirstFrameId(I.bag, topic, static_cast<const Conversion&>(conv));
  };
  topics_ = I.merger->ConfigureStreams(p, in_bag, ros_common::Infos(Conversions()), how);
  try {
    I.view = std::make_unique<rosbag::View>(I.bag, rosbag::TopicQuery(I.merger->BagTopics()));
  } catch (const std::exception& e) {
    throw DataError(I.path + ": cannot read the bag's index: " + e.what());
  }
}

RosbagSource::~RosbagSource() = default;

std::map<std::string, std::map<std::string, long>> RosbagSource::Dropped() const { return impl_->merger->Dropped(); }

std::optional<Measurement> RosbagSource::Next() {
  Impl& I = *impl_;
  return I.merger->Next([&I] { return I.ReadOne(); });
}

}  // namespace kestrel::rosbag_source
