// rosbag2's SQLite storage (.db3): table `topics` (id, name, type,
// serialization_format, offered_qos_profiles) and table `messages` (id,
// topic_id, timestamp in ns, data = the CDR bytes). Read in (timestamp, id)
// order with one streaming statement, so memory does not grow with the file.
#include <sqlite3.h>

#include <map>
#include <memory>

#include "kestrel/error.hpp"
#include "storage.hpp"

namespace kestrel::rosbag2 {

namespace {

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path) : path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      throw DataError(path_ + ": not a readable rosbag2 SQLite database (" + sqlite3_errmsg(db) + ")");
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  /// true: a row; false: done. Errors (a damaged file) are DataErrors.
  bool Step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw DataError(path_ + ": reading the SQLite database fails (" + sqlite3_errmsg(sqlite3_db_handle(s_)) +
                    "): damaged or truncated");
  }
  sqlite3_stmt* get() { return s_; }
  std::string Text(int col) {
    const auto* p = sqlite3_column_text(s_, col);
    return p ? reinterpret_cast<const char*>(p) : "";
  }

 private:
  sqlite3_stmt* s_ = nullptr;
  const std::string& path_;
};

/// A database handle closed with its owner (also when a constructor throws).
using Db = std::unique_ptr<sqlite3, decltype(&sqlite3_close)>;

class SqliteReader final : public StorageReader {
 public:
  explicit SqliteReader(std::string path) : path_(std::move(path)) {
    sqlite3* raw = nullptr;
    const int rc = sqlite3_open_v2(path_.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
    handle_.reset(raw);
    if (rc != SQLITE_OK)
      throw DataError(path_ + ": cannot open the SQLite database: " + (raw ? sqlite3_errmsg(raw) : "out of memory"));
    db_ = raw;
    // The file is untrusted: no schema-defined functions or views run, no writes to the schema.
    sqlite3_db_config(db_, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
    sqlite3_db_config(db_, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr);
    for (const char* table : {"topics", "messages"}) {
      Statement s(db_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='" + std::string(table) + "'", path_);
      if (!s.Step() || sqlite3_column_int(s.get(), 0) != 1)
        throw DataError(path_ + ": not a rosbag2 SQLite database: it has no table '" + table + "'");
    }
    std::map<std::int64_t, std::uint64_t> counts;
    {
      Statement s(db_, "SELECT topic_id, count(*) FROM messages GROUP BY topic_id", path_);
      while (s.Step()) counts[sqlite3_column_int64(s.get(), 0)] = static_cast<std::uint64_t>(sqlite3_column_int64(s.get(), 1));
    }
    Statement s(db_, "SELECT id, name, type, serialization_format FROM topics ORDER BY id", path_);
    while (s.Step()) {
      const std::int64_t id = sqlite3_column_int64(s.get(), 0);
      TopicMeta t{s.Text(1), s.Text(2), s.Text(3), counts[id]};
      names_[id] = t.name;
      topics_.push_back(std::move(t));
    }
  }
  ~SqliteReader() override { read_.reset(); }  // statements before the handle

  const std::vector<TopicMeta>& Topics() const override { return topics_; }

  void Select(const std::set<std::string>& topics) override {
    std::string ids;
    for (const auto& [id, name] : names_)
      if (topics.count(name)) ids += (ids.empty() ? "" : ",") + std::to_string(id);
    read_ = std::make_unique<Statement>(
        db_, "SELECT id, topic_id, timestamp, data FROM messages WHERE topic_id IN (" + ids + ") ORDER BY timestamp, id",
        path_);
  }

  bool Next(StoredMessage* out) override {
    if (!read_) Select({});
    if (!read_->Step()) return false;
    sqlite3_stmt* s = read_->get();
    row_ = sqlite3_column_int64(s, 0);
    auto name = names_.find(sqlite3_column_int64(s, 1));
    if (name == names_.end())
      throw DataError(path_ + ": the message with id " + std::to_string(row_) + " has an unknown topic_id");
    out->topic = &name->second;
    out->log_time = sqlite3_column_int64(s, 2);
    out->data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 3));
    out->size = static_cast<std::size_t>(sqlite3_column_bytes(s, 3));
    return true;
  }

  std::string Position() const override { return "the message with id " + std::to_string(row_); }

 private:
  std::string path_;
  Db handle_{nullptr, &sqlite3_close};
  sqlite3* db_ = nullptr;
  std::vector<TopicMeta> topics_;
  std::map<std::int64_t, std::string> names_;
  std::unique_ptr<Statement> read_;
  std::int64_t row_ = 0;
};

class SqliteWriter final : public StorageWriter {
 public:
  explicit SqliteWriter(std::string path) : path_(std::move(path)) {
    sqlite3* raw = nullptr;
    const int rc = sqlite3_open_v2(path_.c_str(), &raw, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
    handle_.reset(raw);
    if (rc != SQLITE_OK) throw Error(path_ + ": cannot create the SQLite database");
    db_ = raw;
    Exec("PRAGMA journal_mode=OFF; PRAGMA synchronous=OFF;"
         "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
         "INSERT INTO schema VALUES (3, 'humble');"
         "CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);"
         "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
         "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
         "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, "
         "data BLOB NOT NULL);"
         "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
         "BEGIN;");
    if (sqlite3_prepare_v2(db_, "INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)", -1, &insert_,
                           nullptr) != SQLITE_OK)
      throw Error(path_ + ": " + sqlite3_errmsg(db_));
  }
  ~SqliteWriter() override { sqlite3_finalize(insert_); }  // before the handle closes

  void AddTopic(const std::string& name, const std::string& type, const std::string& /*definition*/) override {
    if (ids_.count(name)) throw Error(path_ + ": topic " + name + " declared twice");
    const auto id = static_cast<std::int64_t>(ids_.size() + 1);
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_, "INSERT INTO topics VALUES (?, ?, ?, 'cdr', '')", -1, &s, nullptr);
    sqlite3_bind_int64(s, 1, id);
    sqlite3_bind_text(s, 2, name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s, 3, type.c_str(), -1, SQLITE_TRANSIENT);
    const int rc = sqlite3_step(s);
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) throw Error(path_ + ": cannot add topic " + name + ": " + sqlite3_errmsg(db_));
    ids_[name] = id;
  }

  void Write(const std::string& topic, std::int64_t log_time, const std::vector<std::uint8_t>& data) override {
    auto it = ids_.find(topic);
    if (it == ids_.end()) throw Error(path_ + ": message on undeclared topic " + topic);
    sqlite3_reset(insert_);
    sqlite3_bind_int64(insert_, 1, it->second);
    sqlite3_bind_int64(insert_, 2, log_time);
    sqlite3_bind_blob(insert_, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(insert_) != SQLITE_DONE) throw Error(path_ + ": cannot write a message: " + sqlite3_errmsg(db_));
  }

  void Close() override { Exec("COMMIT;"); }

 private:
  void Exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string why = err ? err : "?";
      sqlite3_free(err);
      throw Error(path_ + ": " + why);
    }
  }
  std::string path_;
  Db handle_{nullptr, &sqlite3_close};
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  std::map<std::string, std::int64_t> ids_;
};

}  // namespace

std::unique_ptr<StorageReader> OpenSqlite(const std::string& path) { return std::make_unique<SqliteReader>(path); }
std::unique_ptr<StorageWriter> CreateSqlite(const std::string& path) { return std::make_unique<SqliteWriter>(path); }

}  // namespace kestrel::rosbag2
