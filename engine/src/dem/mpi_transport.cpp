// RankTransport over MPI. Counts travel as int, as MPI-3 takes them: a block over 2^31
// elements is refused rather than cut.
#include "shaker/dem/mpi_transport.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace shaker {

namespace {

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

int as_count(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error(std::string("MPI: ") + what + " of " + std::to_string(n) +
                            " elements exceeds one message");
  return static_cast<int>(n);
}

}  // namespace

MpiTransport::MpiTransport(MPI_Comm comm) : comm_(comm) {
  check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
}

void MpiTransport::all_gather_blocks(std::span<double> values, std::span<const std::size_t> begin) {
  all_gather_blocks(values.data(), MPI_DOUBLE, begin);
}

void MpiTransport::all_gather_blocks(std::span<std::uint32_t> values, std::span<const std::size_t> begin) {
  all_gather_blocks(values.data(), MPI_UINT32_T, begin);
}

void MpiTransport::all_gather_blocks(void* values, MPI_Datatype type, std::span<const std::size_t> begin) {
  counts_.resize(size_);
  displacements_.resize(size_);
  for (int r = 0; r < size_; ++r) {
    counts_[r] = as_count(begin[r + 1] - begin[r], "a rank's block");
    displacements_[r] = as_count(begin[r], "a block's offset");
  }
  check(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, values, counts_.data(), displacements_.data(), type,
                       comm_),
        "MPI_Allgatherv");
}

std::vector<std::byte> MpiTransport::all_gather_bytes(std::span<const std::byte> mine) {
  int count = as_count(mine.size(), "a rank's bytes");
  counts_.resize(size_);
  displacements_.resize(size_);
  check(MPI_Allgather(&count, 1, MPI_INT, counts_.data(), 1, MPI_INT, comm_), "MPI_Allgather");
  std::size_t total = 0;
  for (int r = 0; r < size_; ++r) {
    displacements_[r] = as_count(total, "the gathered bytes");
    total += static_cast<std::size_t>(counts_[r]);
  }
  std::vector<std::byte> all(total);
  check(MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts_.data(), displacements_.data(), MPI_BYTE,
                       comm_),
        "MPI_Allgatherv");
  return all;
}

std::vector<std::byte> MpiTransport::gather_bytes(std::span<const std::byte> mine) {
  int count = as_count(mine.size(), "a rank's bytes");
  counts_.resize(size_);
  displacements_.resize(size_);
  check(MPI_Gather(&count, 1, MPI_INT, counts_.data(), 1, MPI_INT, 0, comm_), "MPI_Gather");
  std::size_t total = 0;
  if (rank_ == 0)
    for (int r = 0; r < size_; ++r) {
      displacements_[r] = as_count(total, "the gathered bytes");
      total += static_cast<std::size_t>(counts_[r]);
    }
  std::vector<std::byte> all(total);
  check(MPI_Gatherv(mine.data(), count, MPI_BYTE, all.data(), counts_.data(), displacements_.data(), MPI_BYTE, 0,
                    comm_),
        "MPI_Gatherv");
  return all;
}

void MpiTransport::max(std::span<double> values) {
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size(), "a reduction"), MPI_DOUBLE, MPI_MAX, comm_),
        "MPI_Allreduce");
}

void MpiTransport::min(std::span<double> values) {
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size(), "a reduction"), MPI_DOUBLE, MPI_MIN, comm_),
        "MPI_Allreduce");
}

void MpiTransport::sum(std::span<std::uint64_t> values) {
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size(), "a reduction"), MPI_UINT64_T, MPI_SUM,
                      comm_),
        "MPI_Allreduce");
}

void MpiTransport::exchange(std::span<const int> peers, std::span<const std::vector<double>> send,
                            std::span<std::vector<double>> receive) {
  constexpr int tag = 7;
  requests_.resize(2 * peers.size());
  for (std::size_t k = 0; k < peers.size(); ++k)
    check(MPI_Irecv(receive[k].data(), as_count(receive[k].size(), "a ghost message"), MPI_DOUBLE, peers[k], tag, comm_,
                    &requests_[k]),
          "MPI_Irecv");
  for (std::size_t k = 0; k < peers.size(); ++k)
    check(MPI_Isend(send[k].data(), as_count(send[k].size(), "a ghost message"), MPI_DOUBLE, peers[k], tag, comm_,
                    &requests_[peers.size() + k]),
          "MPI_Isend");
  check(MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
}

}  // namespace shaker
