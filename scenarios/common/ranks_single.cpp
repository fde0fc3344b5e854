// Ranks without MPI: one rank, the lead, and no followers.
#include <tbb/info.h>

#include <cstdlib>

#include "ranks.hpp"
#include "shaker/dem/rank_transport.hpp"

namespace shaker {

bool Ranks::launched_follower() { return false; }
bool Ranks::launched() { return false; }
void Ranks::hold_back_follower_output() {}
void Ranks::restore_follower_output() {}
Ranks::Ranks(int&, char**&) : cores_(tbb::info::default_concurrency()) {}
Ranks::~Ranks() = default;
RankTransport* Ranks::transport() { return nullptr; }
void Ranks::abort(int code) { std::_Exit(code); }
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
