#include "wavecue/rt/record.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wavecue::rt {
namespace {
constexpr char kMagic[8] = {'W', 'V', 'C', 'R', 'E', 'C', '0', '1'};
constexpr std::uint32_t kVersion = 1;
}  // namespace

std::string record_schema() {
  std::string s;
#define WAVECUE_X(t, n) s += (s.empty() ? "" : ",") + std::string(#n) + ":" #t;
  WAVECUE_RECORD_FIELDS(WAVECUE_X)
#undef WAVECUE_X
  return s;
}

std::size_t record_field_count() noexcept { return sizeof(Record) / 8; }
static_assert(sizeof(Record) % 8 == 0);

void Recorder::start(const std::string& path, RecordRing& ring, time_ns drain_period, int cpu) {
  stop();
  path_ = path;
  ring_ = &ring;
  period_ = drain_period;
  cpu_ = cpu;
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error("recording " + path + ": " + std::strerror(errno));
  const std::string schema = record_schema();
  const std::uint32_t hdr[4] = {kVersion, static_cast<std::uint32_t>(sizeof(Record)),
                                static_cast<std::uint32_t>(record_field_count()),
                                static_cast<std::uint32_t>(schema.size())};
  std::fwrite(kMagic, 1, sizeof kMagic, file_);
  std::fwrite(hdr, sizeof hdr[0], 4, file_);
  std::fwrite(schema.data(), 1, schema.size(), file_);
  std::fflush(file_);
  stop_.store(false);
  thread_ = std::thread([this] { drain(); });
}

void Recorder::drain() noexcept {
  pthread_setname_np(pthread_self(), "wc-recorder");
  if (cpu_ >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu_, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  }
  std::vector<Record> batch(1024);
  for (;;) {
    const bool last = stop_.load();
    // Pop everything available, in batches.
    for (;;) {
      std::size_t n = 0;
      while (n < batch.size() && ring_->pop(batch[n])) ++n;
      if (n == 0) break;
      if (std::fwrite(batch.data(), sizeof(Record), n, file_) != n) write_errors_.fetch_add(1);
      written_.fetch_add(n);
    }
    std::fflush(file_);
    if (last) break;
    std::this_thread::sleep_for(std::chrono::nanoseconds(period_));
  }
}

void Recorder::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (file_) {
    std::fflush(file_);
    fsync(fileno(file_));
    std::fclose(file_);
    file_ = nullptr;
  }
}

Recording read_recording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("recording " + path + ": cannot open");
  char magic[8];
  std::uint32_t hdr[4];
  in.read(magic, 8);
  in.read(reinterpret_cast<char*>(hdr), sizeof hdr);
  if (!in || std::memcmp(magic, kMagic, 8) != 0)
    throw std::runtime_error("recording " + path + ": not a wavecue recording (bad magic)");
  if (hdr[0] != kVersion)
    throw std::runtime_error("recording " + path + ": format version " + std::to_string(hdr[0]) +
                             ", this reader knows " + std::to_string(kVersion));
  if (hdr[1] != sizeof(Record) || hdr[2] != record_field_count() || hdr[3] > 1'000'000)
    throw std::runtime_error("recording " + path + ": record layout differs from this build's");
  std::string schema(hdr[3], '\0');
  in.read(schema.data(), hdr[3]);
  if (schema != record_schema())
    throw std::runtime_error("recording " + path + ": schema differs from this build's");
  Recording r;
  std::stringstream ss(schema);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto c = item.rfind(':');
    r.names.push_back(item.substr(0, c));
    r.types.push_back(item.back());
  }
  Record rec;
  for (;;) {
    in.read(reinterpret_cast<char*>(&rec), sizeof rec);
    if (in.gcount() == static_cast<std::streamsize>(sizeof rec)) {
      r.records.push_back(rec);
      continue;
    }
    r.truncated = in.gcount() > 0;
    break;
  }
  return r;
}

void write_recording_csv(const Recording& r, std::FILE* out) {
  for (std::size_t i = 0; i < r.names.size(); ++i)
    std::fprintf(out, "%s%s", i ? "," : "", r.names[i].c_str());
  std::fputc('\n', out);
  for (const auto& rec : r.records) {
    std::uint64_t w[sizeof(Record) / 8];
    std::memcpy(w, &rec, sizeof rec);
    for (std::size_t i = 0; i < r.names.size(); ++i) {
      if (i) std::fputc(',', out);
      if (r.types[i] == 'd') {
        double d;
        std::memcpy(&d, &w[i], 8);
        std::fprintf(out, "%.9g", d);
      } else if (r.types[i] == 'i') {
        std::fprintf(out, "%lld", static_cast<long long>(static_cast<std::int64_t>(w[i])));
      } else {
        std::fprintf(out, "%llu", static_cast<unsigned long long>(w[i]));
      }
    }
    std::fputc('\n', out);
  }
}

}  // namespace wavecue::rt
