#include "mpi_runner.hpp"

#include <chrono>
#include <cstdlib>

#if defined(CDEM_WITH_MPI)
#include <mpi.h>
#endif

namespace cdem::study {

bool launched_by_mpi() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
        if (std::getenv(v) != nullptr)
            return true;
    return false;
}

bool mpi_available() {
#if defined(CDEM_WITH_MPI)
    return true;
#else
    return false;
#endif
}

#if defined(CDEM_WITH_MPI)

namespace {

constexpr int tag_request =
    1; // worker → 0: [code, busy ms]; code 0 ready, 1 done, 2 done and failed
constexpr int tag_work = 2;  // 0 → worker: the index into the pending list, −1: stop
constexpr int tag_error = 3; // worker → 0: its record could not be written

struct Finalizer {
    ~Finalizer() {
        int finalized = 0;
        MPI_Finalized(&finalized);
        if (!finalized)
            MPI_Finalize();
    }
};

} // namespace

StudyOutcome run_study_mpi(const ResolvedStudy& study, const std::filesystem::path& dir,
                           const RunOptions& options, const ProgressFn& progress, int* rank_out) {
    MPI_Init(nullptr, nullptr);
    const Finalizer finalize;
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    *rank_out = rank;
    if (size == 1) {
        prepare_folder(study, dir, options.force);
        return run_study(study, dir, options, progress);
    }

    // Rank 0 prepares the folder; the others wait for its verdict.
    int ok = 1;
    std::string refusal;
    if (rank == 0) {
        try {
            prepare_folder(study, dir, options.force);
        } catch (const StudyError& e) {
            ok = 0;
            refusal = e.what();
        }
    }
    MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!ok) {
        if (rank == 0)
            throw StudyError(refusal);
        throw StudyError("rank 0 refused the study folder");
    }

    const auto start = std::chrono::steady_clock::now();
    StudyOutcome out;
    out.realisations =
        static_cast<std::int64_t>(study.cells.size()) * study.definition.realisations;
    if (rank == 0) {
        const std::vector<WorkItem> work = pending(study, dir, options.shard, options.shards);
        out.already = shard_size(study, options.shard, options.shards) -
                      static_cast<std::int64_t>(work.size());
        // The pending list to every worker: the same order, so an index names the same item.
        std::vector<std::int64_t> flat;
        for (const WorkItem& w : work) {
            flat.push_back(static_cast<std::int64_t>(w.cell));
            flat.push_back(w.realisation);
        }
        std::int64_t n = static_cast<std::int64_t>(work.size());
        MPI_Bcast(&n, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
        if (n > 0)
            MPI_Bcast(flat.data(), static_cast<int>(2 * n), MPI_INT64_T, 0, MPI_COMM_WORLD);
        Progress p{0, n, 0};
        if (progress)
            progress(p);
        std::int64_t next = 0;
        int active = size - 1;
        bool failed_write = false;
        std::string write_error;
        while (active > 0) {
            std::int64_t message[2];
            MPI_Status status;
            MPI_Recv(message, 2, MPI_INT64_T, MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
            if (status.MPI_TAG == tag_error) {
                failed_write = true;
                write_error = "a worker could not write its record (rank " +
                              std::to_string(status.MPI_SOURCE) + "): see its message";
            } else if (message[0] != 0) {
                ++p.done;
                p.failed += message[0] == 2;
                out.busy_seconds += 1e-3 * static_cast<double>(message[1]);
                if (progress)
                    progress(p);
            }
            std::int64_t reply = -1;
            if (!failed_write && next < n)
                reply = next++;
            MPI_Send(&reply, 1, MPI_INT64_T, status.MPI_SOURCE, tag_work, MPI_COMM_WORLD);
            if (reply < 0)
                --active;
        }
        out.ran = p.done;
        out.failed = p.failed;
        if (failed_write)
            throw StudyError(write_error);
        if (options.shards == 1) {
            CollectOutcome merged = collect(dir);
            out.merged = merged.merged;
            out.damaged = std::move(merged.damaged);
            out.replaced = std::move(merged.replaced);
        }
    } else {
        std::int64_t n = 0;
        MPI_Bcast(&n, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
        std::vector<std::int64_t> flat(static_cast<std::size_t>(2 * n));
        if (n > 0)
            MPI_Bcast(flat.data(), static_cast<int>(2 * n), MPI_INT64_T, 0, MPI_COMM_WORLD);
        std::int64_t message[2] = {0, 0};
        int tag = tag_request;
        for (;;) {
            MPI_Send(message, 2, MPI_INT64_T, 0, tag, MPI_COMM_WORLD);
            std::int64_t k = -1;
            MPI_Recv(&k, 1, MPI_INT64_T, 0, tag_work, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            if (k < 0)
                break;
            const WorkItem item{static_cast<std::size_t>(flat[2 * k]), flat[2 * k + 1]};
            try {
                const io::RecordStamp s = run_realisation(study, item, dir);
                const bool normal = s.status == "failed" || s.status == "max_strain";
                message[0] = normal ? 1 : 2;
                message[1] = static_cast<std::int64_t>(1e3 * s.run_time);
                tag = tag_request;
                ++out.ran;
                out.failed += !normal;
            } catch (const std::exception& e) {
                std::fprintf(stderr, "error: rank %d: %s\n", rank, e.what());
                message[0] = 0;
                tag = tag_error;
            }
        }
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

#else

StudyOutcome run_study_mpi(const ResolvedStudy& study, const std::filesystem::path& dir,
                           const RunOptions& options, const ProgressFn& progress, int* rank) {
    *rank = 0;
    prepare_folder(study, dir, options.force);
    return run_study(study, dir, options, progress);
}

#endif

} // namespace cdem::study
