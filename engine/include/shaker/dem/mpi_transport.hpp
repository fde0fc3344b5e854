#pragma once
// The soft-disk engine's collective operations (rank_transport.hpp) over an MPI
// communicator. In the shaker_mpi library, built where an MPI is found.
#include <mpi.h>

#include "shaker/dem/rank_transport.hpp"

namespace shaker {

class MpiTransport final : public RankTransport {
 public:
  // `comm` must outlive the transport (MPI_COMM_WORLD, or a communicator of the caller's).
  explicit MpiTransport(MPI_Comm comm);

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void all_gather_blocks(std::span<double> values, std::span<const std::size_t> begin) override;
  void all_gather_blocks(std::span<std::uint32_t> values, std::span<const std::size_t> begin) override;
  std::vector<std::byte> all_gather_bytes(std::span<const std::byte> mine) override;
  std::vector<std::byte> gather_bytes(std::span<const std::byte> mine) override;
  void max(std::span<double> values) override;
  void min(std::span<double> values) override;
  void sum(std::span<std::uint64_t> values) override;
  void exchange(std::span<const int> peers, std::span<const std::vector<double>> send,
                std::span<std::vector<double>> receive) override;

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::vector<int> counts_, displacements_;  // scratch of the gathers
  std::vector<MPI_Request> requests_;        // of the exchange

  void all_gather_blocks(void* values, MPI_Datatype type, std::span<const std::size_t> begin);
};

}  // namespace shaker
