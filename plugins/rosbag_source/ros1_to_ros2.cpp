// kestrel-ros1-to-ros2 IN.bag OUT_FOLDER [--storage mcap|sqlite3] [--compression zstd|lz4|none]
//
// Converts the messages of a ROS1 bag that Kestrel's sources read (the conversion table's
// types: sensor_msgs/Imu, nav_msgs/Odometry, ...) into a ROS 2 bag folder, keeping every
// topic name and receive time, so that one recording can be read by both the `rosbag` and
// the `rosbag2` source (docs/plugins/rosbag2.md); topics of other types are listed and left
// out. The ROS1 wire format of a message is read field by field into the ROS 2 structs
// (ros2_messages.hpp) by Ros1WireReader: the same fields in the same order, except that a
// ROS1 Header starts with a `seq` (dropped), ROS1 packs fields without alignment and its
// strings carry no NUL; then they are written as CDR.
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <ros/serialization.h>

#include <CLI/CLI.hpp>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <set>

#include "bag2.hpp"
#include "bag_format_check.hpp"
#include "kestrel/error.hpp"
#include "ros2_messages.hpp"
#include "ros_messages.hpp"

namespace kestrel::rosbag_source {

namespace {

namespace m2 = rosbag2::msg;

/// Reads a ROS1-serialised message into a ROS 2 struct (see the file comment).
class Ros1WireReader {
 public:
  Ros1WireReader(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  template <class T>
  void operator()(T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      std::uint8_t b = 0;
      Raw(&b, 1);
      v = b != 0;
    } else if constexpr (std::is_arithmetic_v<T>) {
      Raw(&v, sizeof v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      std::uint32_t len = 0;
      Raw(&len, 4);
      Need(len);
      v.assign(reinterpret_cast<const char*>(p_ + pos_), len);
      pos_ += len;
    } else if constexpr (rosbag2::IsStdArray<T>::value) {
      for (auto& x : v) (*this)(x);
    } else if constexpr (std::is_same_v<T, m2::Header>) {
      std::uint32_t seq = 0, sec = 0;
      Raw(&seq, 4);
      Raw(&sec, 4);
      if (sec > static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max()))
        throw std::runtime_error("header.stamp.sec " + std::to_string(sec) + " is past ROS 2's int32 seconds");
      v.stamp.sec = static_cast<std::int32_t>(sec);
      (*this)(v.stamp.nanosec);
      (*this)(v.frame_id);
    } else {
      Fields(*this, v);
    }
  }
  bool AtEnd() const { return pos_ == n_; }

 private:
  void Need(std::size_t k) const {
    if (pos_ + k > n_) throw std::runtime_error("the ROS1 message ends at byte " + std::to_string(n_));
  }
  void Raw(void* dst, std::size_t k) {
    Need(k);
    std::memcpy(dst, p_ + pos_, k);
    pos_ += k;
  }
  const std::uint8_t* p_;
  std::size_t n_, pos_ = 0;
};

using Converter = std::vector<std::uint8_t> (*)(const std::uint8_t*, std::size_t);

template <class M>
std::vector<std::uint8_t> Convert(const std::uint8_t* p, std::size_t n) {
  M m{};
  Ros1WireReader r(p, n);
  r(m);
  if (!r.AtEnd()) throw std::runtime_error("the ROS1 message has bytes past its fields");
  return rosbag2::ToCdr(m);
}

struct Type {
  std::string ros2;
  Converter convert;
};

template <class M>
std::pair<std::string, Type> Entry() {
  const std::string ros2 = m2::TypeName<M>();
  return {ros_common::Ros1TypeName(ros2), Type{ros2, &Convert<M>}};
}

const std::map<std::string, Type>& Types() {
  static const std::map<std::string, Type> t = {
      Entry<m2::Imu>(), Entry<m2::Odometry>(), Entry<m2::PoseStamped>(), Entry<m2::PoseWithCovarianceStamped>(),
      Entry<m2::PointStamped>(), Entry<m2::TwistStamped>(), Entry<m2::NavSatFix>(), Entry<m2::Range>(),
      Entry<m2::FluidPressure>(), Entry<m2::Bool>(), Entry<m2::String>(), Entry<m2::Float64>(), Entry<m2::Float32>(),
  };
  return t;
}

int Run(const std::string& in, const std::string& out, const std::string& storage, const std::string& compression) {
  CheckBagFormat(in);  // the record structure, before librosbag trusts it
  rosbag::Bag bag;
  try {
    bag.open(in, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw DataError(in + ": not a readable ROS bag: " + e.what());
  }
  rosbag2::McapWriteOptions o;
  o.compression = rosbag2::ParseMcapCompression(compression);
  rosbag2::Bag2Writer writer(out, storage, o);
  std::map<std::string, const Type*> topics;  // converted topic -> type
  std::map<std::string, std::string> skipped;  // topic -> why
  std::map<std::string, long> counts;
  rosbag::View view(bag);
  for (const rosbag::ConnectionInfo* c : view.getConnections()) {
    auto t = Types().find(c->datatype);
    if (t == Types().end()) {
      skipped[c->topic] = c->datatype + " (not a type Kestrel reads)";
      continue;
    }
    if (c->md5sum != "*" && c->md5sum != Md5Of(c->datatype)) {
      skipped[c->topic] = c->datatype + " with md5sum " + c->md5sum + " (not the standard definition)";
      continue;
    }
    if (topics.count(c->topic) && topics[c->topic] != &t->second) {
      skipped[c->topic] = "several message types";
      continue;
    }
    topics[c->topic] = &t->second;
  }
  for (const auto& [name, why] : skipped) topics.erase(name);
  for (const auto& [name, type] : topics) writer.AddTopic(name, type->ros2, m2::Definition(type->ros2));
  std::vector<std::uint8_t> buf;
  for (const rosbag::MessageInstance& m : view) {
    auto t = topics.find(m.getTopic());
    if (t == topics.end()) continue;
    buf.resize(m.size());
    ros::serialization::OStream os(buf.data(), static_cast<std::uint32_t>(buf.size()));
    m.write(os);
    std::vector<std::uint8_t> cdr;
    try {
      cdr = t->second->convert(buf.data(), buf.size());
    } catch (const std::exception& e) {
      throw DataError(in + ": topic '" + t->first + "' message " + std::to_string(counts[t->first]) + ": " + e.what());
    }
    const ros::Time& rt = m.getTime();
    writer.Write(t->first, FromRosTime(rt.sec, rt.nsec), cdr);
    ++counts[t->first];
  }
  writer.Close();
  std::cout << "wrote " << out << " (" << storage << "):";
  for (const auto& [name, n] : counts) std::cout << " " << name << " " << n;
  std::cout << "\n";
  for (const auto& [name, why] : skipped) std::cout << "  left out " << name << ": " << why << "\n";
  return 0;
}

}  // namespace

}  // namespace kestrel::rosbag_source

int main(int argc, char** argv) {
  CLI::App app{"kestrel-ros1-to-ros2: a ROS1 bag's topics of the types Kestrel reads, as a ROS 2 bag folder"};
  std::string in, out, storage = "mcap", compression = "zstd";
  app.add_option("input", in, "the ROS1 bag")->required();
  app.add_option("output", out, "the ROS 2 bag folder to write (replaced if it is a bag folder)")->required();
  app.add_option("--storage", storage, "mcap or sqlite3")->check(CLI::IsMember({"mcap", "sqlite3"}));
  app.add_option("--compression", compression, "MCAP chunks: zstd, lz4 or none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  CLI11_PARSE(app, argc, argv);
  try {
    return kestrel::rosbag_source::Run(in, out, storage, compression);
  } catch (const std::exception& e) {
    std::cerr << "kestrel-ros1-to-ros2: " << e.what() << "\n";
    return 1;
  }
}
