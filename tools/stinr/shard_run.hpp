#pragma once
// reconstruct's shard options apart from the command (cmd_reconstruct.cpp): --shard K/N parsed,
// --check-only (with --summary-out, the video's summary a shard's --summary reads), and a shard's
// frames checked against its summary.
#include "io/dataset.hpp"
#include "pipeline/reconstruct.hpp"
#include "reconstruct_output.hpp"
#include "summary_file.hpp"

namespace stinr::cli {

// --shard K/N: whole numbers with 0 <= K < N, for the INR, without --gt or --metrics-json.
pipeline::Options::Shard parse_shard(const Flags& o, bool inr);
// --check-only: the options (checked already) and the data read and checked as a run would,
// the INR's windows and this shard's, and with --summary-out the summary; nothing else is written.
void check_only(const Flags& o, const pipeline::Options& po, const PrepareOptions& prep);
// A shard's frames (from `first`) against the summary it was given: the video's frame count and
// frame shape, and each frame's checksum.
// The PSF, dark frame and truth files against the checksums the summary recorded of them
// (the frames are checked by check_summary): before any data is read.
void check_summary_inputs(const SummaryFile& f, const Flags& o);
void check_summary(const SummaryFile& f, const DataPair& d, const Flags& o, int first);

}  // namespace stinr::cli
