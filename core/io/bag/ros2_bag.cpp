// ROS 2 bags in rosbag2's sqlite3 storage: metadata.yaml names the storage
// and its .db3 files; each holds topics(id, name, type, serialization_format)
// and messages(id, topic_id, timestamp, data) with CDR data.
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "framework/errors.h"
#include "io/bag/bag_reader.h"
#include "io/bag/cdr.h"

namespace orchard::bag {
namespace fs = std::filesystem;

namespace {

// The two fields of metadata.yaml that matter here; the file is rosbag2's
// own plain block YAML, so a line scan reads it.
struct Metadata {
  std::string storage, compression;
  std::vector<std::string> files;
};

std::string trimmed(std::string s) {
  const auto a = s.find_first_not_of(" \t\r\"'");
  const auto b = s.find_last_not_of(" \t\r\"'");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

Metadata readMetadata(const fs::path& yaml) {
  std::ifstream in(yaml);
  if (!in) throw IoError(yaml.string(), "cannot open");
  Metadata m;
  bool inFiles = false;
  for (std::string line; std::getline(in, line);) {
    const std::string t = trimmed(line);
    if (t.rfind("storage_identifier:", 0) == 0) m.storage = trimmed(t.substr(19));
    if (t.rfind("compression_format:", 0) == 0) m.compression = trimmed(t.substr(19));
    if (t.rfind("relative_file_paths:", 0) == 0) {
      inFiles = true;
      continue;
    }
    if (inFiles && t.rfind("- ", 0) == 0) m.files.push_back(trimmed(t.substr(2)));
    else if (inFiles && !t.empty()) inFiles = false;
  }
  return m;
}

struct Db {
  sqlite3* db = nullptr;
  std::string path;
  ~Db() {
    if (db) sqlite3_close(db);
  }
};

struct Statement {
  sqlite3_stmt* s = nullptr;
  Statement(sqlite3* db, const char* sql, const std::string& path) {
    if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK)
      throw IoError(path, std::string("not a rosbag2 sqlite3 database (") + sqlite3_errmsg(db) + ")");
  }
  ~Statement() { sqlite3_finalize(s); }
};

class Ros2Bag final : public IndexedBag {
 public:
  explicit Ros2Bag(std::string path) : IndexedBag(std::move(path)) {
    std::vector<fs::path> files;
    std::error_code ec;
    if (fs::is_directory(path_, ec)) {
      const Metadata meta = readMetadata(fs::path(path_) / "metadata.yaml");
      if (meta.storage == "mcap")
        throw IoError(path_, "a ROS 2 bag in MCAP storage, which OrchardLab does not read; convert it to sqlite3 "
                             "with `ros2 bag convert -i BAG -o out.yaml` (out.yaml: output_bags: [{uri: "
                             "BAG_sqlite, storage_id: sqlite3}])");
      if (!meta.storage.empty() && meta.storage != "sqlite3")
        throw IoError(path_, "storage '" + meta.storage + "' (OrchardLab reads sqlite3 bags)");
      if (!meta.compression.empty())
        throw IoError(path_, "a ROS 2 bag compressed with " + meta.compression +
                                 ", which OrchardLab does not read; write it uncompressed with `ros2 bag convert -i BAG -o "
                                 "out.yaml` (out.yaml: output_bags: [{uri: BAG_plain, storage_id: sqlite3}])");
      for (const std::string& f : meta.files) files.push_back(fs::path(path_) / f);
      if (files.empty())
        for (const auto& e : fs::directory_iterator(path_, ec))
          if (e.path().extension() == ".db3") files.push_back(e.path());
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(path_);
    }
    if (files.empty()) throw IoError(path_, "a ROS 2 bag folder without .db3 files");
    for (const fs::path& f : files) openDb(f.string());
  }

  std::string format() const override { return "ROS 2 bag (sqlite3)"; }
  void read(const MessageRef& m, PointCloud2Msg& out) const override { decode(m, out, MsgKind::PointCloud2); }
  void read(const MessageRef& m, ImageMsg& out) const override { decode(m, out, MsgKind::Image); }
  void read(const MessageRef& m, CompressedImageMsg& out) const override { decode(m, out, MsgKind::CompressedImage); }
  void read(const MessageRef& m, CameraInfoMsg& out) const override { decode(m, out, MsgKind::CameraInfo); }

 private:

  void openDb(const std::string& file) {
    auto db = std::make_unique<Db>();
    db->path = file;
    if (sqlite3_open_v2(file.c_str(), &db->db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
      throw IoError(file, std::string("cannot open the bag database: ") + sqlite3_errmsg(db->db));
    // A database cut short (the recorder's disk filled, a copy stopped) has
    // fewer pages than its header counts, which SQLite refuses as corrupt
    // unless writable_schema is set; then it reads the pages that are there,
    // and the rows on missing pages fail one by one (read-only all the same).
    sqlite3_exec(db->db, "PRAGMA writable_schema=ON", nullptr, nullptr, nullptr);
    const std::size_t dbIndex = dbs_.size();
    std::map<long long, std::string> names;
    {
      Statement s(db->db, "SELECT id, name, type, serialization_format FROM topics", file);
      while (sqlite3_step(s.s) == SQLITE_ROW) {
        const auto text = [&](int c) {
          const unsigned char* t = sqlite3_column_text(s.s, c);
          return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
        };
        const std::string name = text(1);
        if (text(3) != "cdr") throw IoError(file, "topic " + name + " is serialised as '" + text(3) + "', not CDR");
        names[sqlite3_column_int64(s.s, 0)] = name;
        topics_[name].type = text(2);
      }
    }
    // Only the header's stamp of each message is read here (its first 12
    // bytes); the data comes when a frame asks for it. A damaged database
    // yields the rows before the damage.
    Statement s(db->db, "SELECT id, topic_id, timestamp, substr(data, 1, 12) FROM messages ORDER BY timestamp, id",
                file);
    int rc;
    while ((rc = sqlite3_step(s.s)) == SQLITE_ROW) {
      const auto topic = names.find(sqlite3_column_int64(s.s, 1));
      if (topic == names.end()) continue;
      MessageRef m;
      m.topic = topic->second;
      m.recordNs = sqlite3_column_int64(s.s, 2);
      m.handle = (static_cast<std::uint64_t>(dbIndex) << 48) | static_cast<std::uint64_t>(sqlite3_column_int64(s.s, 0));
      const auto* head = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.s, 3));
      const int n = sqlite3_column_bytes(s.s, 3);
      try {
        m.stampNs = cdrStampNs(head, static_cast<std::size_t>(n), file);
      } catch (const IoError&) {
        m.stampNs = m.recordNs;  // a message too short for a header: its read will say so
      }
      topics_[m.topic].messages.push_back(m);
    }
    if (rc != SQLITE_DONE) {
      std::size_t read = 0;
      for (const auto& [name, t] : topics_) read += t.messages.size();
      damage_ = file + ": " + sqlite3_errmsg(db->db) + " after " + std::to_string(read) +
                " messages (a recording cut short?); the messages before it are read";
    }
    dbs_.push_back(std::move(db));
  }

  template <class Msg>
  void decode(const MessageRef& m, Msg& out, MsgKind kind) const {
    const std::string where = requireKind(m, kind);
    const Db& db = *dbs_.at(m.handle >> 48);
    Statement s(db.db, "SELECT data FROM messages WHERE id = ?", db.path);
    sqlite3_bind_int64(s.s, 1, static_cast<sqlite3_int64>(m.handle & ((1ULL << 48) - 1)));
    if (sqlite3_step(s.s) != SQLITE_ROW) throw IoError(where, std::string("cannot read it: ") + sqlite3_errmsg(db.db));
    const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.s, 0));
    const std::vector<std::uint8_t> bytes(data, data + sqlite3_column_bytes(s.s, 0));
    decodeCdr(bytes, out, where);
  }

  std::vector<std::unique_ptr<Db>> dbs_;
};

}  // namespace

std::unique_ptr<BagReader> openRos2Bag(const std::string& path) { return std::make_unique<Ros2Bag>(path); }

}  // namespace orchard::bag
