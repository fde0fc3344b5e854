#pragma once
// What the soft-disk engine needs from the processes one system is divided over (MPI
// ranks, each stepping a contiguous run of tiles: tile_ranks.hpp): the collective
// operations of a step and of a list build. The engine holds only this interface, so that
// it builds and runs without MPI; the MPI implementation is mpi_transport.hpp, in the
// shaker_mpi library where an MPI is found.
//
// Every operation is collective (all ranks call it, in the same order), and is called
// from the thread that started MPI (MPI_THREAD_FUNNELED).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace shaker {

class RankTransport {
 public:
  virtual ~RankTransport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;

  // values[begin[r] .. begin[r + 1]) of rank r to every rank, in place (begin: size() + 1
  // ascending offsets, the same on every rank).
  virtual void all_gather_blocks(std::span<double> values, std::span<const std::size_t> begin) = 0;
  virtual void all_gather_blocks(std::span<std::uint32_t> values, std::span<const std::size_t> begin) = 0;
  // Every rank's bytes to every rank, concatenated in rank order.
  virtual std::vector<std::byte> all_gather_bytes(std::span<const std::byte> mine) = 0;
  // The same, to rank 0 only (the others get nothing).
  virtual std::vector<std::byte> gather_bytes(std::span<const std::byte> mine) = 0;
  // Element by element over the ranks, in place on every rank: exact, so the same bits
  // whatever the order the ranks are combined in.
  virtual void max(std::span<double> values) = 0;
  virtual void min(std::span<double> values) = 0;
  virtual void sum(std::span<std::uint64_t> values) = 0;
  // Point to point: send[k] to peers[k] and receive[k] (already sized) from it, for every k.
  virtual void exchange(std::span<const int> peers, std::span<const std::vector<double>> send,
                        std::span<std::vector<double>> receive) = 0;
};

}  // namespace shaker
