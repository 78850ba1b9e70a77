/* SPDX-License-Identifier: Apache-2.0 */
// MPI scale-out of the campaign: each rank flies the run indices = rank (mod size); the merge
// is exact (integer sums, the minimum of min_h, the lowest run index attaining it), so N ranks
// give the merged result of one rank. Without MPI (IMCBF_HAVE_MPI undefined) one rank.
#include "campaign.hpp"

#ifdef IMCBF_HAVE_MPI
#include <mpi.h>
#endif

namespace imcbf::campaign {

#ifdef IMCBF_HAVE_MPI
bool mpi_available() { return true; }

void mpi_init(int* argc, char*** argv)
{
    int done = 0;
    MPI_Initialized(&done);
    if (done == 0) MPI_Init(argc, argv);
}

void mpi_finalize()
{
    int init = 0, fin = 0;
    MPI_Initialized(&init);
    MPI_Finalized(&fin);
    if (init != 0 && fin == 0) MPI_Finalize();
}

int mpi_rank()
{
    int init = 0, r = 0;
    MPI_Initialized(&init);
    if (init != 0) MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

int mpi_size()
{
    int init = 0, n = 1;
    MPI_Initialized(&init);
    if (init != 0) MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
}

void merge_ranks(Summary& s)
{
    if (mpi_size() <= 1) return;
    constexpr size_t kN = 7;  // counts before the status histogram
    uint64_t counts[kN + IMCBF_STATUS_COUNT] = {s.runs, s.violating_runs, s.violation_samples, s.not_in_si, s.draws,
                                                s.step_errors, s.reached_face};
    for (size_t k = 0; k < IMCBF_STATUS_COUNT; ++k) counts[kN + k] = s.status[k];
    uint64_t sums[kN + IMCBF_STATUS_COUNT] = {};
    MPI_Allreduce(counts, sums, kN + IMCBF_STATUS_COUNT, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    double min_h = 0.0;
    MPI_Allreduce(&s.min_h, &min_h, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    double start_h = 0.0, first_h = 0.0;
    MPI_Allreduce(&s.min_start_h, &start_h, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(&s.min_first_period_h, &first_h, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    s.min_start_h = start_h;
    s.min_first_period_h = first_h;
    // the lowest index among the ranks that attain the minimum (64-bit, unlike MPI_MINLOC's int)
    const uint64_t mine = (s.min_h == min_h) ? s.min_index : UINT64_MAX;
    uint64_t index = UINT64_MAX;
    MPI_Allreduce(&mine, &index, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
    s.runs = sums[0];
    s.violating_runs = sums[1];
    s.violation_samples = sums[2];
    s.not_in_si = sums[3];
    s.draws = sums[4];
    s.step_errors = sums[5];
    s.reached_face = sums[6];
    for (size_t k = 0; k < IMCBF_STATUS_COUNT; ++k) s.status[k] = sums[kN + k];
    s.min_h = min_h;
    s.min_index = index;
}
#else
bool mpi_available() { return false; }
void mpi_init(int*, char***) {}
void mpi_finalize() {}
int mpi_rank() { return 0; }
int mpi_size() { return 1; }
void merge_ranks(Summary&) {}
#endif

}  // namespace imcbf::campaign
