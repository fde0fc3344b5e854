#include "shaker/io/run_output.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace shaker {

namespace {
double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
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

RunOutput::RunOutput(const std::string& path, bool overwrite, double flush_seconds)
    : path_(path), flush_seconds_(flush_seconds), last_flush_(now_seconds()) {
  namespace fs = std::filesystem;
  if (fs::exists(path) && !overwrite)
    throw std::invalid_argument("output " + path + " exists (use --overwrite to replace it)");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  fs::remove(partial_path());
  file_ = h5::File::create(partial_path());
}

std::unique_ptr<RunOutput> RunOutput::resume(const std::string& path, double flush_seconds) {
  std::unique_ptr<RunOutput> out(new RunOutput());
  out->path_ = path;
  out->flush_seconds_ = flush_seconds;
  out->last_flush_ = now_seconds();
  out->file_ = h5::File::open_write(out->partial_path());
  return out;
}

RunOutput::~RunOutput() = default;

void RunOutput::append(const std::string& name, double value) {
  const std::string path = name.front() == '/' ? name : "/timeseries/" + name;
  auto it = sets_.find(path);
  if (it == sets_.end()) {
    const auto slash = path.rfind('/');
    h5::Handle g = group(path.substr(0, slash));
    it = sets_.emplace(path, h5::AppendableDataset(g.get(), path.substr(slash + 1), 0, 1024, false)).first;
  }
  it->second.append(std::span<const double>(&value, 1));
}

void RunOutput::append_row(const std::string& path, std::span<const double> row, std::size_t chunk_rows) {
  auto it = sets_.find(path);
  if (it == sets_.end()) {
    const auto slash = path.rfind('/');
    h5::Handle g = group(path.substr(0, slash).empty() ? "/" : path.substr(0, slash));
    it = sets_.emplace(path, h5::AppendableDataset(g.get(), path.substr(slash + 1), row.size(), chunk_rows, true)).first;
  }
  it->second.append(row);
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
  file_.flush();
  last_flush_ = now_seconds();
}

void RunOutput::finish() {
  if (finished_) return;
  sets_.clear();
  file_ = h5::File();
  std::filesystem::rename(partial_path(), path_);
  finished_ = true;
}

}  // namespace shaker
