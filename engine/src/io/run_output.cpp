#include "shaker/io/run_output.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "shaker/io/durable_files.hpp"

namespace shaker {

namespace {
double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Runs HDF5 operations on the output file; a failure becomes an OutputError naming the
// file and, where the system gave one, its reason (no space left, file too large). HDF5
// buffers writes, so most failures surface at a flush or close.
template <class F>
void writing(const std::string& file, F&& operations) {
  errno = 0;
  try {
    operations();
  } catch (const std::runtime_error& e) {
    const int reason = errno;
    throw OutputError("writing " + file + " failed: " + e.what() +
                      (reason != 0 ? std::string(" (") + std::strerror(reason) + ")" : std::string()));
  }
}
}  // namespace

void Summary::print(std::FILE* out) const {
  for (const auto& e : entries) {
    if (e.is_text)
      std::fprintf(out, "%s: %s\n", e.name.c_str(), e.text.c_str());
    else
      std::fprintf(out, "%s: %.10g\n", e.name.c_str(), e.number);
  }
}

void Summary::write(hid_t loc) const {
  for (const auto& e : entries) {
    if (e.is_text)
      h5::set_attribute(loc, e.name, e.text);
    else
      h5::set_attribute(loc, e.name, e.number);
  }
}

RunOutput::RunOutput(const std::string& path, const std::string& run_id, double flush_seconds)
    : path_(path), flush_seconds_(flush_seconds), last_flush_(now_seconds()) {
  writing(partial_path(), [&] {
    file_ = h5::File::create(partial_path());
    h5::Handle root = group("/");
    h5::set_attribute(root.get(), "run_id", run_id);
  });
}

std::string RunOutput::run_id() const {
  h5::Handle root = group("/");
  return h5::has_attribute(root.get(), "run_id") ? h5::read_string_attribute(root.get(), "run_id") : std::string();
}

std::unique_ptr<RunOutput> RunOutput::resume(const std::string& path, double flush_seconds) {
  std::unique_ptr<RunOutput> out(new RunOutput());
  out->path_ = path;
  out->flush_seconds_ = flush_seconds;
  out->last_flush_ = now_seconds();
  const std::string kept = checkpoint_output_path_for(path);
  if (std::filesystem::exists(kept)) copy_durably(kept, out->partial_path());
  out->file_ = h5::File::open_write(out->partial_path());
  return out;
}

RunOutput::~RunOutput() = default;

void RunOutput::append(const std::string& name, double value) {
  writing(partial_path(), [&] {
    const std::string path = name.front() == '/' ? name : "/timeseries/" + name;
    auto it = sets_.find(path);
    if (it == sets_.end()) {
      const auto slash = path.rfind('/');
      h5::Handle g = group(path.substr(0, slash));
      it = sets_.emplace(path, h5::AppendableDataset(g.get(), path.substr(slash + 1), 0, 1024, false)).first;
    }
    it->second.append(std::span<const double>(&value, 1));
  });
}

void RunOutput::append_row(const std::string& path, std::span<const double> row, std::size_t chunk_rows) {
  writing(partial_path(), [&] {
    auto it = sets_.find(path);
    if (it == sets_.end()) {
      const auto slash = path.rfind('/');
      h5::Handle g = group(path.substr(0, slash).empty() ? "/" : path.substr(0, slash));
      it = sets_.emplace(path, h5::AppendableDataset(g.get(), path.substr(slash + 1), row.size(), chunk_rows, true))
               .first;
    }
    it->second.append(row);
  });
}

std::map<std::string, std::size_t> RunOutput::row_counts() const {
  std::map<std::string, std::size_t> rows;
  for (const auto& [path, set] : sets_) rows[path] = set.rows();
  return rows;
}

void RunOutput::truncate(const std::map<std::string, std::size_t>& rows) {
  for (const auto& [path, n] : rows) {
    auto it = sets_.find(path);
    if (it == sets_.end()) it = sets_.emplace(path, h5::AppendableDataset::reopen(file_.id(), path)).first;
    it->second.truncate(n);
  }
}

void RunOutput::flush_if_due() {
  if (now_seconds() - last_flush_ >= flush_seconds_) flush();
}

void RunOutput::flush() {
  writing(partial_path(), [&] { file_.flush(); });
  last_flush_ = now_seconds();
}

void RunOutput::keep_for_checkpoint() {
  flush();
  try {
    copy_durably(partial_path(), checkpoint_output_path_for(path_));
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }
}

void RunOutput::finish() {
  if (finished_) return;
  writing(partial_path(), [&] {
    file_.flush();
    sets_.clear();
    file_.close();
  });
  std::error_code ec;
  std::filesystem::rename(partial_path(), path_, ec);
  if (ec) throw OutputError("renaming " + partial_path() + " to " + path_ + " failed: " + ec.message());
  finished_ = true;
  std::filesystem::remove(checkpoint_output_path_for(path_), ec);
}

}  // namespace shaker
