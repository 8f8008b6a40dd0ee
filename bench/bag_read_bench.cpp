// kestrel_bench_bag_read ROS2_BAG [ROS1_BAG ...] [--repeat N]: read throughput of the data
// sources on the same recording, through the plugins as a pipeline reads them (decode,
// checks, reordering): messages per second, MB per second of file, and the peak memory of
// the reading process. Each measurement runs in its own child process (fork), so that the
// peak resident set size is the reader's alone; the sources alternate, and the median of N
// repeats is printed, with every ratio against the first bag given (the baseline).
//
// Every topic of the first bag is read, as the first Kestrel type its ROS type converts to
// (ros_common::ConversionTable): the ROS1 bag of the same data must have the same topics.
// A bag is a ROS 2 folder or file (source rosbag2) or a ROS1 .bag (source rosbag).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "bag2.hpp"
#include "bag_kind.hpp"
#include "config/validate.hpp"
#include "plugins/plugin_registry.hpp"
#include "ros2_messages.hpp"

namespace fs = std::filesystem;
using namespace kestrel;

namespace {

struct Figures {
  double seconds = 0;
  long messages = 0;
  long peak_kib = 0;
};

std::uint64_t BytesOf(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return fs::file_size(path, ec);
  std::uint64_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(path, ec))
    if (e.is_regular_file()) n += e.file_size();
  return n;
}

/// The data section for `bag`: every topic of the reference bag as its default Kestrel type.
std::string DataYaml(const std::string& bag, const std::vector<rosbag2::TopicMeta>& topics) {
  const bool ros1 = ros_common::DetectBagKind(bag) == ros_common::BagKind::kRos1;
  std::string y = std::string("source: ") + (ros1 ? "rosbag" : "rosbag2") + "\nfile: '" + bag + "'\ntopics:\n";
  const auto table = ros_common::Infos(rosbag2::Conversions());
  for (const auto& t : topics) {
    const auto can = ros_common::ProducibleTypes(table, ros_common::Ros1TypeName(t.type));
    if (can.empty()) continue;
    y += "  " + t.name + ": {type: " + can.front() + "}\n";
  }
  return y;
}

Figures Measure(const PluginRegistry& registry, const std::string& yaml_file) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    Figures f;
    try {
      config::Node n = config::LoadYamlFile(yaml_file);
      const std::string source = n.Find("source")->scalar;
      const PluginDescriptor& d = registry.Get(source).d();
      DiagnosticSink sink;
      const auto t0 = std::chrono::steady_clock::now();
      Params p = config::Validate(n, d.schema, "data", sink, {"source"});
      sink.ThrowIfAny();
      auto s = d.make_source(SourceSetup{p});
      while (s->Next()) ++f.messages;
      f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kestrel_bench_bag_read: %s\n", e.what());
      _exit(1);
    }
    if (write(fds[1], &f, sizeof f) != static_cast<ssize_t>(sizeof f)) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  Figures f;
  const bool got = read(fds[0], &f, sizeof f) == static_cast<ssize_t>(sizeof f);
  close(fds[0]);
  int status = 0;
  struct rusage ru {};
  wait4(pid, &status, 0, &ru);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("the reading process failed");
  f.peak_kib = ru.ru_maxrss;
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> bags;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "-h" || a == "--help") {
      std::cout << "usage: kestrel_bench_bag_read ROS2_BAG [ROS1_BAG ...] [--repeat N]\n";
      return 0;
    } else bags.push_back(a);
  }
  if (bags.empty()) {
    std::cerr << "usage: kestrel_bench_bag_read ROS2_BAG [ROS1_BAG ...] [--repeat N]\n";
    return 2;
  }
  try {
    PluginRegistry registry;
    registry.Scan(PluginRegistry::SearchPath({}));
    const rosbag2::Bag2Reader reference(bags.front());
    const std::string tmp = (fs::temp_directory_path() / ("kestrel_bench_bag_read_" + std::to_string(getpid()))).string();
    fs::create_directories(tmp);
    std::vector<std::string> yamls;
    for (std::size_t k = 0; k < bags.size(); ++k) {
      yamls.push_back(tmp + "/data_" + std::to_string(k) + ".yaml");
      FILE* f = std::fopen(yamls.back().c_str(), "w");
      if (!f) throw std::runtime_error(yamls.back() + ": cannot write");
      const std::string y = DataYaml(fs::absolute(bags[k]).string(), reference.Topics());
      const bool ok = std::fwrite(y.data(), 1, y.size(), f) == y.size();
      if (std::fclose(f) != 0 || !ok) throw std::runtime_error(yamls.back() + ": cannot write");
    }
    std::vector<std::vector<Figures>> runs(bags.size());
    for (int r = 0; r < repeat; ++r)
      for (std::size_t k = 0; k < bags.size(); ++k) runs[k].push_back(Measure(registry, yamls[k]));
    fs::remove_all(tmp);
    std::printf("| bag | size (MB) | messages | read (s) | messages/s | MB/s | peak RSS (MiB) | messages/s vs first |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|---:|\n");
    double base = 0;
    for (std::size_t k = 0; k < bags.size(); ++k) {
      auto v = runs[k];
      std::sort(v.begin(), v.end(), [](const Figures& a, const Figures& b) { return a.seconds < b.seconds; });
      const Figures& m = v[v.size() / 2];
      const double mb = static_cast<double>(BytesOf(bags[k])) / 1e6;
      const double rate = static_cast<double>(m.messages) / m.seconds;
      if (k == 0) base = rate;
      long peak = 0;
      for (const auto& f : runs[k]) peak = std::max(peak, f.peak_kib);
      std::printf("| %s | %.0f | %ld | %.2f | %.3g | %.0f | %.0f | %.2f |\n", bags[k].c_str(), mb, m.messages, m.seconds,
                  rate, mb / m.seconds, static_cast<double>(peak) / 1024.0, rate / base);
    }
  } catch (const std::exception& e) {
    std::cerr << "kestrel_bench_bag_read: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
