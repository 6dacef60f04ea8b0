#include "apps/mpi_task_runner.h"

#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "ident/core/parallel_for.h"

namespace hydroid {
namespace {

void append_length(std::string* out, std::uint64_t n) { out->append(reinterpret_cast<const char*>(&n), sizeof n); }

std::uint64_t read_length(const std::vector<char>& in, std::size_t* at) {
  std::uint64_t n = 0;
  if (*at + sizeof n > in.size()) throw std::runtime_error("MPI task results: truncated message");
  std::memcpy(&n, in.data() + *at, sizeof n);
  *at += sizeof n;
  return n;
}

int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("MPI task results: " + std::to_string(n) + " bytes, more than one MPI message holds");
  return static_cast<int>(n);
}

}  // namespace

MpiTaskRunner::MpiTaskRunner() : owner_(std::this_thread::get_id()) {
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

void MpiTaskRunner::run(const SharedTasks& tasks) const {
  if (size_ < 2 || std::this_thread::get_id() != owner_ || busy_) {
    parallel_for(tasks.count, tasks.threads, tasks.run);
    return;
  }
  struct Busy {
    bool& flag;
    explicit Busy(bool& f) : flag(f) { flag = true; }
    ~Busy() { flag = false; }
  } busy(busy_);
  const std::size_t ranks = static_cast<std::size_t>(size_), rank = static_cast<std::size_t>(rank_);
  std::vector<std::size_t> mine;
  for (std::size_t i = rank; i < tasks.count; i += ranks) mine.push_back(i);
  parallel_for(mine.size(), tasks.threads, [&](std::size_t k) { tasks.run(mine[k]); });

  // This rank's results, in task order, each as its length then its bytes.
  std::string packed;
  for (std::size_t i : mine) {
    const std::string bytes = tasks.encode(i);
    append_length(&packed, bytes.size());
    packed += bytes;
  }
  const int length = as_count(packed.size());
  std::vector<int> lengths(ranks), offsets(ranks);
  MPI_Allgather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, MPI_COMM_WORLD);
  std::size_t total = 0;
  for (std::size_t r = 0; r < ranks; ++r) {
    offsets[r] = as_count(total);
    total += static_cast<std::size_t>(lengths[r]);
  }
  std::vector<char> all(std::max<std::size_t>(total, 1));
  MPI_Allgatherv(packed.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
                 MPI_COMM_WORLD);

  // The other ranks' results, decoded in task order (task i came from rank i mod N).
  std::vector<std::size_t> next(ranks);
  for (std::size_t r = 0; r < ranks; ++r) next[r] = static_cast<std::size_t>(offsets[r]);
  for (std::size_t i = 0; i < tasks.count; ++i) {
    const std::size_t from = i % ranks;
    if (from == rank) continue;
    const std::uint64_t n = read_length(all, &next[from]);
    if (next[from] + n > static_cast<std::size_t>(offsets[from]) + static_cast<std::size_t>(lengths[from]))
      throw std::runtime_error("MPI task results: truncated message from rank " + std::to_string(from));
    tasks.decode(i, std::string(all.data() + next[from], n));
    next[from] += n;
  }
}

}  // namespace hydroid
