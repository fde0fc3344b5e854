#pragma once
// The time a cache line takes to go from one core to another and back, measured: what
// each synchronization between two threads costs on this machine. A virtual machine's
// two logical cores may share an L3 or sit on different chiplets (or sockets) of the
// host, and that changes from one boot, or hour, to the next; two threads' speed-up on a
// step of ~20 us follows it, where two independent processes do not.
namespace shaker::bench {

// Mean round trip in nanoseconds of a value passed between two threads pinned to logical
// CPUs 0 and 1 (~0.1-0.2 s, once per process); 0 when there are fewer than two or they
// cannot be pinned.
double core_round_trip_ns();

}  // namespace shaker::bench
