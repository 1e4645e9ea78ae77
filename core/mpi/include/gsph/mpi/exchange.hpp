// Byte exchanges between the ranks of a communicator (MPI_Alltoallv, MPI_Gatherv), and the
// reductions the distributed run needs. Counts are bytes; one message per pair of ranks.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <vector>

namespace gsph::mpi {

struct Received {
  std::vector<char> bytes;
  std::vector<std::size_t> offset;  // per source rank, size ranks + 1
};

// Sends out[q] to every rank q and returns what every rank sent here, ordered by source.
Received allToAll(MPI_Comm comm, const std::vector<std::vector<char>>& out);
// Every rank's bytes at rank 0 (ordered by rank); empty elsewhere.
Received gatherToRoot(MPI_Comm comm, const std::vector<char>& mine);

double maxOverRanks(MPI_Comm comm, double v);
std::uint64_t minOverRanks(MPI_Comm comm, std::uint64_t v);
std::uint64_t sumOverRanks(MPI_Comm comm, std::uint64_t v);
bool anyRank(MPI_Comm comm, bool v);
void sumOverRanks(MPI_Comm comm, std::vector<std::uint64_t>& v);  // in place

}  // namespace gsph::mpi
