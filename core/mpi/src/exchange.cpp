// MPI exchanges (see mpi/exchange.hpp).
#include "gsph/mpi/exchange.hpp"

#include <limits>
#include <stdexcept>

namespace gsph::mpi {

namespace {
int asCount(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("MPI exchange: a message of " + std::to_string(n) + " bytes exceeds 2^31 - 1");
  return static_cast<int>(n);
}
}  // namespace

Received allToAll(MPI_Comm comm, const std::vector<std::vector<char>>& out) {
  int ranks = 0;
  MPI_Comm_size(comm, &ranks);
  std::vector<int> sendCount(ranks), recvCount(ranks), sendDispl(ranks + 1, 0), recvDispl(ranks + 1, 0);
  for (int q = 0; q < ranks; ++q) sendCount[q] = asCount(out[q].size());
  MPI_Alltoall(sendCount.data(), 1, MPI_INT, recvCount.data(), 1, MPI_INT, comm);
  std::vector<char> send;
  for (int q = 0; q < ranks; ++q) {
    sendDispl[q + 1] = asCount(std::size_t(sendDispl[q]) + out[q].size());
    send.insert(send.end(), out[q].begin(), out[q].end());
  }
  Received r;
  r.offset.assign(ranks + 1, 0);
  for (int q = 0; q < ranks; ++q) {
    recvDispl[q + 1] = asCount(std::size_t(recvDispl[q]) + std::size_t(recvCount[q]));
    r.offset[q + 1] = recvDispl[q + 1];
  }
  r.bytes.resize(r.offset[ranks]);
  MPI_Alltoallv(send.data(), sendCount.data(), sendDispl.data(), MPI_BYTE, r.bytes.data(), recvCount.data(),
                recvDispl.data(), MPI_BYTE, comm);
  return r;
}

Received gatherToRoot(MPI_Comm comm, const std::vector<char>& mine) {
  int ranks = 0, rank = 0;
  MPI_Comm_size(comm, &ranks);
  MPI_Comm_rank(comm, &rank);
  const int n = asCount(mine.size());
  std::vector<int> count(ranks, 0), displ(ranks + 1, 0);
  MPI_Gather(&n, 1, MPI_INT, count.data(), 1, MPI_INT, 0, comm);
  Received r;
  if (rank == 0) {
    r.offset.assign(ranks + 1, 0);
    for (int q = 0; q < ranks; ++q) {
      displ[q + 1] = asCount(std::size_t(displ[q]) + std::size_t(count[q]));
      r.offset[q + 1] = displ[q + 1];
    }
    r.bytes.resize(r.offset[ranks]);
  }
  MPI_Gatherv(mine.data(), n, MPI_BYTE, r.bytes.data(), count.data(), displ.data(), MPI_BYTE, 0, comm);
  return r;
}

double maxOverRanks(MPI_Comm comm, double v) {
  double out = 0;
  MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_MAX, comm);
  return out;
}
std::uint64_t minOverRanks(MPI_Comm comm, std::uint64_t v) {
  std::uint64_t out = 0;
  MPI_Allreduce(&v, &out, 1, MPI_UINT64_T, MPI_MIN, comm);
  return out;
}
std::uint64_t sumOverRanks(MPI_Comm comm, std::uint64_t v) {
  std::uint64_t out = 0;
  MPI_Allreduce(&v, &out, 1, MPI_UINT64_T, MPI_SUM, comm);
  return out;
}
bool anyRank(MPI_Comm comm, bool v) {
  int in = v ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, comm);
  return out != 0;
}
void sumOverRanks(MPI_Comm comm, std::vector<std::uint64_t>& v) {
  MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_UINT64_T, MPI_SUM, comm);
}

}  // namespace gsph::mpi
