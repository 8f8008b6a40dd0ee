#include "mat_source.hpp"

#include <matio.h>

#include <boost/config.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "kestrel/error.hpp"
#include "kestrel/measurement.hpp"
#include "kestrel/time.hpp"

namespace kestrel::mat_source {
namespace {

/// A numeric 2-D variable as doubles, column-major, with its shape.
struct Matrix {
  std::size_t rows = 0, cols = 0;
  std::vector<double> data;
  double at(std::size_t r, std::size_t c) const { return data[r + c * rows]; }
};

template <typename T>
void Copy(const void* p, std::size_t n, std::vector<double>* out) {
  const T* v = static_cast<const T*>(p);
  out->resize(n);
  for (std::size_t i = 0; i < n; ++i) (*out)[i] = static_cast<double>(v[i]);
}

const char* ClassName(matio_classes c) {
  switch (c) {
    case MAT_C_CELL: return "cell array";
    case MAT_C_STRUCT: return "struct";
    case MAT_C_CHAR: return "char array";
    case MAT_C_SPARSE: return "sparse matrix";
    case MAT_C_FUNCTION: return "function handle";
    case MAT_C_OBJECT: return "object";
    default: return "numeric array";
  }
}

class File {
 public:
  explicit File(const std::string& path) : path_(path), mat_(Mat_Open(path.c_str(), MAT_ACC_RDONLY)) {
    if (!mat_) throw DataError(path + ": not a readable MATLAB .mat file (libmatio could not open it)");
  }
  ~File() {
    if (mat_) Mat_Close(mat_);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  /// Every variable's name and shape, for messages.
  std::string Listing() {
    std::string s;
    Mat_Rewind(mat_);
    while (matvar_t* v = Mat_VarReadNextInfo(mat_)) {
      std::string shape;
      for (int i = 0; i < v->rank; ++i) shape += (i ? "x" : "") + std::to_string(v->dims[i]);
      s += (s.empty() ? "" : ", ") + std::string(v->name ? v->name : "?") + " (" + shape + ")";
      Mat_VarFree(v);
    }
    return s.empty() ? "none" : s;
  }

  /// The variable `name` as a 2-D numeric matrix; errors name file and variable.
  Matrix Read(const std::string& name, const std::string& key) {
    matvar_t* v = Mat_VarRead(mat_, name.c_str());
    if (!v) throw DataError(path_ + ": " + key + ": no variable '" + name + "'; the file has: " + Listing());
    Matrix m;
    std::string problem;
    if (v->rank != 2) problem = "has " + std::to_string(v->rank) + " dimensions; expected a 2-D array";
    else if (v->isComplex) problem = "is complex";
    else if (v->class_type == MAT_C_CELL || v->class_type == MAT_C_STRUCT || v->class_type == MAT_C_CHAR ||
             v->class_type == MAT_C_SPARSE || v->class_type == MAT_C_FUNCTION || v->class_type == MAT_C_OBJECT)
      problem = std::string("is a ") + ClassName(v->class_type) + "; expected a numeric array";
    if (problem.empty()) {
      m.rows = v->dims[0];
      m.cols = v->dims[1];
      const std::size_t n = m.rows * m.cols;
      switch (v->class_type) {
        case MAT_C_DOUBLE: Copy<double>(v->data, n, &m.data); break;
        case MAT_C_SINGLE: Copy<float>(v->data, n, &m.data); break;
        case MAT_C_INT8: Copy<std::int8_t>(v->data, n, &m.data); break;
        case MAT_C_UINT8: Copy<std::uint8_t>(v->data, n, &m.data); break;
        case MAT_C_INT16: Copy<std::int16_t>(v->data, n, &m.data); break;
        case MAT_C_UINT16: Copy<std::uint16_t>(v->data, n, &m.data); break;
        case MAT_C_INT32: Copy<std::int32_t>(v->data, n, &m.data); break;
        case MAT_C_UINT32: Copy<std::uint32_t>(v->data, n, &m.data); break;
        case MAT_C_INT64: Copy<std::int64_t>(v->data, n, &m.data); break;
        case MAT_C_UINT64: Copy<std::uint64_t>(v->data, n, &m.data); break;
        default: problem = "has a numeric class libmatio did not convert";
      }
      if (problem.empty() && n > 0 && !v->data) problem = "has no data";
    }
    Mat_VarFree(v);
    if (!problem.empty()) throw DataError(path_ + ": " + key + ": variable '" + name + "' " + problem);
    return m;
  }

 private:
  std::string path_;
  mat_t* mat_;
};

std::string Shape(const Matrix& m) { return std::to_string(m.rows) + "x" + std::to_string(m.cols); }

}  // namespace

struct MatSource::Impl {
  struct Topic {
    std::string name, type;
    std::vector<Time> stamps;
    std::vector<Eigen::VectorXd> values;
    std::string variable;
    std::size_t next = 0;
  };
  std::string path;
  std::vector<Topic> topics;  ///< in name order (ties are delivered in this order)
};

MatSource::MatSource(const SourceSetup& setup) : impl_(std::make_unique<Impl>()) {
  const Params& p = setup.params;
  Impl& I = *impl_;
  I.path = std::filesystem::path(p.String("file")).lexically_normal().string();
  std::error_code ec;
  if (!std::filesystem::exists(I.path, ec)) p.Fail("file", "file not found: " + I.path);
  if (!std::filesystem::is_regular_file(I.path, ec)) p.Fail("file", "not a file: " + I.path);
  File file(I.path);
  const auto& cfg = p.Map("topics");
  if (cfg.empty()) p.Fail("topics", "expected at least one topic: {<topic>: {variable: <name>, type: <kestrel type>}}");
  std::map<std::string, Matrix> times;
  for (const auto& [name, tp] : cfg) {
    const std::string type = tp->String("type");
    const MeasurementType* mt = FindMeasurementType(type);
    if (!mt || !mt->label_field.empty())
      tp->Fail("type", "type " + type + " has no numeric fields this source can fill");
    const std::string var = tp->String("variable");
    const std::string tvar = tp->Has("time") ? tp->String("time") : p.Has("time") ? p.String("time") : "";
    if (tvar.empty()) tp->Fail("time", "no time variable: give time: <variable> here or for the whole source");
    const std::string key = tp->key_path();
    if (!times.count(tvar)) times[tvar] = file.Read(tvar, p.Has("time") && !tp->Has("time") ? "data.time" : key + ".time");
    const Matrix& t = times[tvar];
    if (t.rows != 1 && t.cols != 1)
      throw DataError(I.path + ": " + key + ": time variable '" + tvar + "' is " + Shape(t) +
                      "; expected one row or one column of stamps");
    const std::size_t n = t.rows * t.cols;
    const Matrix m = file.Read(var, key + ".variable");
    // Columns to read: all (the type's field count), or the listed ones (0-based).
    std::vector<long> cols;
    if (tp->Has("columns")) {
      for (double c : tp->Vector("columns")) cols.push_back(static_cast<long>(c));
    } else {
      for (std::size_t k = 0; k < mt->fields.size(); ++k) cols.push_back(static_cast<long>(k));
    }
    if (cols.size() != mt->fields.size())
      tp->Fail("columns", "type " + type + " has " + std::to_string(mt->fields.size()) + " fields; columns lists " +
                              std::to_string(cols.size()));
    // One sample per row (N x k) or per column (k x N), N = the number of stamps.
    const bool by_row = m.rows == n, by_col = !by_row && m.cols == n;
    const std::size_t width = by_row ? m.cols : m.rows;
    std::string fields;
    for (const auto& f : mt->fields) fields += (fields.empty() ? "" : " ") + f;
    if (!by_row && !by_col)
      throw DataError(I.path + ": " + key + ": variable '" + var + "' is " + Shape(m) + ", but time '" + tvar +
                      "' has " + std::to_string(n) + " stamps: expected " + std::to_string(n) + "x" +
                      std::to_string(mt->fields.size()) + " (one row per stamp: " + fields + ") or its transpose");
    for (long c : cols)
      if (c < 0 || static_cast<std::size_t>(c) >= width)
        throw DataError(I.path + ": " + key + ": variable '" + var + "' is " + Shape(m) + ": it has no column " +
                        std::to_string(c) + " (columns are 0-based; " + std::to_string(width) + " per sample) for " +
                        type + " (" + fields + ")");
    if (!tp->Has("columns") && width != mt->fields.size())
      throw DataError(I.path + ": " + key + ": variable '" + var + "' is " + Shape(m) + ": " + std::to_string(width) +
                      " values per sample, type " + type + " has " + std::to_string(mt->fields.size()) + " (" + fields +
                      "); select them with columns: [...]");
    Impl::Topic topic;
    topic.name = name;
    topic.type = type;
    topic.variable = var;
    const double offset = tp->Double("time_offset_s");
    for (std::size_t i = 0; i < n; ++i) {
      const double s = t.data[i] + offset;
      if (!std::isfinite(s))
        throw DataError(I.path + ": " + key + ": time '" + tvar + "' sample " + std::to_string(i) + " is not finite");
      const Time stamp = FromSeconds(s);
      if (!topic.stamps.empty() && stamp <= topic.stamps.back())
        throw DataError(I.path + ": " + key + ": time '" + tvar + "' sample " + std::to_string(i) + " (" +
                        FormatSeconds(stamp) + " s) is not after the previous one: stamps must increase");
      Eigen::VectorXd v(static_cast<Eigen::Index>(cols.size()));
      for (std::size_t k = 0; k < cols.size(); ++k) {
        v(static_cast<Eigen::Index>(k)) = by_row ? m.at(i, static_cast<std::size_t>(cols[k]))
                                                  : m.at(static_cast<std::size_t>(cols[k]), i);
        if (!std::isfinite(v(static_cast<Eigen::Index>(k))))
          throw DataError(I.path + ": " + key + ": variable '" + var + "' sample " + std::to_string(i) + " field " +
                          mt->fields[k] + " is not finite");
      }
      topic.stamps.push_back(stamp);
      topic.values.push_back(std::move(v));
    }
    if (n == 0) throw DataError(I.path + ": " + key + ": time '" + tvar + "' is empty");
    topics_.push_back({name, type, I.path + " (" + var + ")"});
    I.topics.push_back(std::move(topic));
  }
}

MatSource::~MatSource() = default;

std::optional<Measurement> MatSource::Next() {
  Impl& I = *impl_;
  Impl::Topic* best = nullptr;
  for (auto& t : I.topics)
    if (t.next < t.stamps.size() && (!best || t.stamps[t.next] < best->stamps[best->next])) best = &t;
  if (!best) return std::nullopt;
  Measurement m;
  m.topic = best->name;
  m.type = best->type;
  m.stamp = best->stamps[best->next];
  m.values = best->values[best->next];
  m.origin = I.path + ":" + best->variable + "[" + std::to_string(best->next) + "]";
  ++best->next;
  return m;
}

}  // namespace kestrel::mat_source

// The reader library's one entry point (reader_loader.hpp): opens the source;
// errors are thrown as the engine's exceptions, which both sides share.
extern "C" BOOST_SYMBOL_EXPORT kestrel::DataSource* kestrel_mat_reader_open(const kestrel::SourceSetup& setup) {
  return new kestrel::mat_source::MatSource(setup);
}
