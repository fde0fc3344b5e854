// Ranks without MPI: one rank, the lead, and no followers.
#include <tbb/info.h>

#include "ranks.hpp"

namespace shaker {

bool Ranks::launched_follower() { return false; }
Ranks::Ranks(int&, char**&) : cores_(tbb::info::default_concurrency()) {}
Ranks::~Ranks() = default;
std::string Ranks::share_error(const std::string& error) { return error; }
std::vector<std::int64_t> Ranks::share_list(std::vector<std::int64_t> list) { return list; }
void Ranks::send_result(const std::vector<double>&) {}
void Ranks::send_ending(Ending, const std::string&) {}
bool Ranks::stop_received() { return false; }
void Ranks::collect(const std::function<void(const std::vector<double>&)>&) {}
void Ranks::stop_followers() {}
void Ranks::wait_for_followers(const std::function<void(const std::vector<double>&)>&,
                               const std::function<bool()>&) {}

}  // namespace shaker
