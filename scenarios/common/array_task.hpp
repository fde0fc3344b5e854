#pragma once
// One task of a batch job array: a scene's ensemble member (--member) or a sweep's part
// (--part) run alone, its output in a file of its own beside --out.
#include <cstddef>
#include <string>

namespace shaker {

// The task's index that `flag` (--member, --part) was given as `spec`: a whole number from
// 0, or "slurm" for the array's $SLURM_ARRAY_TASK_ID (arrays numbered from 0). Throws
// std::invalid_argument naming the value when it is not an index below `count`; `last`
// names the last task in that message ("the ensemble's last member") and `count_flag`
// the option that gave `count` ("--ensemble").
std::size_t array_task_index(const std::string& flag, const std::string& spec, std::size_t count,
                             const std::string& last, const std::string& count_flag);

// `out` with `tag` before its .h5: "runs/b.h5", "seed7" -> "runs/b-seed7.h5".
std::string tagged_path(const std::string& out, const std::string& tag);

}  // namespace shaker
