// The MPI side of flexdyn sweep under mpirun: MPI_COMM_WORLD's rank and size, a barrier, and
// the gather of the rows' bytes on rank 0 (MPI_Gather of the sizes, then MPI_Gatherv).
#include "mpi/comm/detail/RanksBackend.hpp"

#include <mpi.h>

#include <climits>
#include <stdexcept>

namespace flexdyn::mpi::detail {

namespace {

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(rc, text, &length);
  throw std::runtime_error(std::string(what) + ": " + std::string(text, length));
}

int count(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error("MPI: more than 2 GiB in one message");
  return static_cast<int>(n);
}

class OpenMpiRanks final : public RanksBackend {
public:
  void initialize() override {
    int initialised = 0;
    check(MPI_Initialized(&initialised), "MPI_Initialized");
    if (!initialised) {
      check(MPI_Init(nullptr, nullptr), "MPI_Init");
      owns_ = true;
    }
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  }

  void finalize() override {
    if (owns_) check(MPI_Finalize(), "MPI_Finalize");
    owns_ = false;
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void barrier() override { check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier"); }

  std::vector<std::string> gather(const std::string& bytes) override {
    const int mine = count(bytes.size());
    std::vector<int> sizes(rank_ == 0 ? size_ : 0), offsets(sizes.size());
    check(MPI_Gather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
    std::size_t total = 0;
    for (std::size_t r = 0; r < sizes.size(); ++r) {
      offsets[r] = count(total);
      total += static_cast<std::size_t>(sizes[r]);
    }
    std::string all(total, '\0');
    check(MPI_Gatherv(bytes.data(), mine, MPI_BYTE, all.data(), sizes.data(), offsets.data(),
                      MPI_BYTE, 0, MPI_COMM_WORLD),
          "MPI_Gatherv");
    std::vector<std::string> out;
    for (std::size_t r = 0; r < sizes.size(); ++r)
      out.push_back(
          all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r])));
    return out;
  }

  std::string broadcast(const std::string& bytes) override {
    int n = rank_ == 0 ? count(bytes.size()) : 0;
    check(MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
    std::string out = rank_ == 0 ? bytes : std::string(static_cast<std::size_t>(n), '\0');
    check(MPI_Bcast(out.data(), n, MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
    return out;
  }

private:
  int rank_ = 0, size_ = 1;
  bool owns_ = false;
};

} // namespace

} // namespace flexdyn::mpi::detail

extern "C" __attribute__((visibility("default"))) flexdyn::mpi::detail::RanksBackend*
flexdyn_create_mpi_ranks() {
  return new flexdyn::mpi::detail::OpenMpiRanks();
}
