#include "mpi_runner.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>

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

// worker → 0: [code, busy ms, cell, realisation]; code 0 ready, 1 done, 2 done and did not end
// normally (the realisation of the last reply)
constexpr int tag_request = 1;
constexpr int tag_work = 2;  // 0 → worker: [cell, realisation], cell −1: stop
constexpr int tag_error = 3; // worker → 0: its record could not be written

struct Finalizer {
    ~Finalizer() {
        int finalized = 0;
        MPI_Finalized(&finalized);
        if (!finalized)
            MPI_Finalize();
    }
};

void send_item(std::int64_t cell, std::int64_t realisation, int to) {
    std::int64_t reply[2] = {cell, realisation};
    MPI_Send(reply, 2, MPI_INT64_T, to, tag_work, MPI_COMM_WORLD);
}

// Rank 0's workers: those waiting for a reply, the realisations queued and running.
struct Workers {
    std::deque<WorkItem> queue;
    std::vector<int> idle;
    std::int64_t running = 0;
    int active = 0; // not told to stop yet

    // Replies to the waiting workers: a realisation each while any is queued; a stop when the
    // study ends (nothing queued or running) or failed. A worker that asks while the
    // realisations left are all running waits: their cells' next rounds may bring more.
    void reply(bool failed) {
        while (!idle.empty()) {
            const bool stop = failed || (queue.empty() && running == 0);
            if (!stop && queue.empty())
                return;
            const int worker = idle.back();
            idle.pop_back();
            if (stop) {
                send_item(-1, -1, worker);
                --active;
                continue;
            }
            send_item(static_cast<std::int64_t>(queue.front().cell), queue.front().realisation,
                      worker);
            queue.pop_front();
            ++running;
        }
    }
};

// Rank 0: the rounds (RoundPlan), each realisation to the next worker that asks, until every
// worker is told to stop.
StudyOutcome hand_out(const ResolvedStudy& study, const std::filesystem::path& dir,
                      const RunOptions& options, const ProgressFn& progress, int size) {
    StudyOutcome out;
    std::int64_t found = 0;
    RoundPlan plan = study_plan(study, dir, options.shard, options.shards, &found);
    const std::vector<WorkItem> first = plan.start();
    Workers w{{first.begin(), first.end()}, {}, 0, size - 1};
    out.already = found;
    Progress p{0, static_cast<std::int64_t>(w.queue.size()), 0, 1, plan.most_rounds()};
    if (progress)
        progress(p);
    std::string error; // a worker's write failure, or a quantity the records do not have
    while (w.active > 0) {
        std::int64_t message[4];
        MPI_Status status;
        MPI_Recv(message, 4, MPI_INT64_T, MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &status);
        if (status.MPI_TAG == tag_error) {
            --w.running;
            error = "a worker could not write its record (rank " +
                    std::to_string(status.MPI_SOURCE) + "): see its message";
        } else if (message[0] != 0) {
            --w.running;
            ++p.done;
            p.failed += message[0] == 2;
            out.busy_seconds += 1e-3 * static_cast<double>(message[1]);
            try {
                if (error.empty() && options.shards == 1)
                    for (const WorkItem& next :
                         plan.recorded({static_cast<std::size_t>(message[2]), message[3]}))
                        w.queue.push_back(next);
            } catch (const StudyError& e) {
                error = e.what();
            }
            p.total = p.done + w.running + static_cast<std::int64_t>(w.queue.size());
            p.round = plan.current_round();
            if (progress)
                progress(p);
        }
        w.idle.push_back(status.MPI_SOURCE);
        w.reply(!error.empty());
    }
    out.realisations = plan.realisations();
    out.ran = p.done;
    out.failed = p.failed;
    if (!error.empty())
        throw StudyError(error);
    return out;
}

// A worker rank: asks rank 0 for a realisation, runs it (writing its record), reports, until
// told to stop.
StudyOutcome work_for_rank_zero(const ResolvedStudy& study, const std::filesystem::path& dir,
                                int rank) {
    StudyOutcome out;
    SpecimenCache specimens; // this rank's: paired realisations it is handed share theirs
    std::int64_t message[4] = {0, 0, -1, -1};
    int tag = tag_request;
    for (;;) {
        MPI_Send(message, 4, MPI_INT64_T, 0, tag, MPI_COMM_WORLD);
        std::int64_t item[2] = {-1, -1};
        MPI_Recv(item, 2, MPI_INT64_T, 0, tag_work, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (item[0] < 0)
            return out;
        try {
            const io::RecordStamp s = run_realisation(
                study, {static_cast<std::size_t>(item[0]), item[1]}, dir, &specimens);
            const bool normal = s.status == "failed" || s.status == "max_strain";
            message[0] = normal ? 1 : 2;
            message[1] = static_cast<std::int64_t>(1e3 * s.run_time);
            message[2] = item[0];
            message[3] = item[1];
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

} // namespace

StudyOutcome run_study_mpi(const ResolvedStudy& study, const std::filesystem::path& dir,
                           const RunOptions& options, const ProgressFn& progress, int* rank_out) {
    MPI_Init(nullptr, nullptr);
    const Finalizer finalize;
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    *rank_out = rank;
    check_options(study, options);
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
    StudyOutcome out = rank == 0 ? hand_out(study, dir, options, progress, size)
                                 : work_for_rank_zero(study, dir, rank);
    if (rank == 0 && options.shards == 1) {
        CollectOutcome merged = collect(dir);
        out.merged = merged.merged;
        out.damaged = std::move(merged.damaged);
        out.replaced = std::move(merged.replaced);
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
