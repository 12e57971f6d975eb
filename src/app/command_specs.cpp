// SPDX-License-Identifier: Apache-2.0
#include "app/command_specs.hpp"

#include "linux/v4l2_camera.hpp"
#include "nav/self_mask.hpp"

namespace panonav::app {
namespace {

// Options several commands share, spelled once so that they read the same everywhere.
constexpr OptionSpec kThreads{.name = "threads",
                              .value = "N",
                              .help = "engine threads, including the calling one",
                              .fallback = "1",
                              .min = 1,
                              .max = 256};
constexpr OptionSpec kIsa{.name = "isa",
                          .value = "NAME",
                          .help = "kernels to run: scalar, avx2, avx512 or neon",
                          .default_note = "$PANONAV_ISA, else the best this CPU runs"};
constexpr OptionSpec kJson{.name = "json", .value = "", .help = "print one JSON object instead"};
constexpr OptionSpec kLimit{.name = "limit",
                            .value = "N",
                            .help = "use only the first N scenes (in name order)",
                            .default_note = "every scene",
                            .min = 1,
                            .max = 100000000};

constexpr OptionSpec kCloudColors{.name = "cloud-colors",
                                  .value = "rgb|semantic",
                                  .help =
                                      "the cloud's colours: the network input's pixels, or "
                                      "the class colours of semantic.png",
                                  .fallback = "rgb"};

constexpr OperandSpec kModel{.name = "MODEL",
                             .help = "a panonav model file (.safetensors, fp32 or int8)"};
constexpr OperandSpec kScenes{.name = "DIR", .help = "a panonav-scenegen folder of scenes"};

constexpr OperandSpec kInferOperands[] = {
    kModel, {.name = "IMAGE", .help = "an equirectangular panorama (PNG or JPEG), any size"}};
constexpr OptionSpec kInferOptions[] = {
    {.name = "out",
     .value = "DIR",
     .help = "output folder (created): depth.npy, logits.npy, labels.png, depth.png, semantic.png",
     .required = true},
    kThreads,
    kIsa,
    {.name = "resize",
     .value = "bicubic|bilinear|area",
     .help = "filter that scales the image to the model's input size",
     .fallback = "bicubic"},
    {.name = "cloud",
     .value = "FILE.ply",
     .help = "also write the frame as a coloured point cloud in the robot frame (binary PLY), "
             "depth scaled as the sectors scale it"},
    kCloudColors,
    {.name = "config",
     .value = "FILE",
     .help = "free-space options file for the cloud's mount (docs/SECTORS.md)",
     .default_note = "the built-in options: 0.5 m high, level"},
};

constexpr OperandSpec kBenchOperands[] = {kModel};
constexpr OptionSpec kBenchOptions[] = {
    kThreads,
    {.name = "frames",
     .value = "K",
     .help = "timed frames (after one warm-up frame); the median is reported",
     .fallback = "3",
     .min = 1,
     .max = 100000},
    kIsa,
    {.name = "peak",
     .value = "",
     .help =
         "also measure this machine's fp32 FMA and int8 dot-product peaks (takes about a second)"},
    kJson,
};

constexpr OperandSpec kSectorsOperands[] = {
    {.name = "DEPTH.npy", .help = "an H x W float32 depth map in metres"},
    {.name = "LABELS.png", .help = "a grey image of class ids, the same size"}};
constexpr OptionSpec kSectorsOptions[] = {
    {.name = "config",
     .value = "FILE",
     .help = "free-space options file (docs/SECTORS.md)",
     .default_note = "the built-in options"},
    kJson,
    {.name = "plot", .value = "FILE.png", .help = "also draw the scan seen from above"},
};

// The --frames defaults are nav::SelfMaskOptions' (checked below), so that the help tells the
// truth about what an option left out does.
constexpr OptionSpec kMaskOptions[] = {
    {.name = "out",
     .value = "MASK.png",
     .help = "the mask to write: 8-bit grey, 255 = body, 0 = world",
     .required = true},
    {.name = "frames",
     .value = "DIR|RECORDING",
     .help = "frames taken while the robot moves: a folder of PNG/JPEG panoramas, or a raw "
             "recording of `panonav record`"},
    {.name = "painted",
     .value = "IMAGE",
     .help = "a panorama with the robot's body painted in one flat colour (PNG: JPEG blurs the "
             "paint's edge)"},
    {.name = "size",
     .value = "WxH",
     .help = "the mask's size: the maps', which is the model's input",
     .fallback = "512x256"},
    {.name = "threshold",
     .value = "N",
     .help = "with --frames: a pixel whose every channel varies by at most N is static",
     .fallback = "12",
     .min = 0,
     .max = 255},
    {.name = "open",
     .value = "R",
     .help = "with --frames: radius of the opening that removes static speckle",
     .fallback = "1",
     .min = 0,
     .max = 64},
    {.name = "close",
     .value = "R",
     .help = "with --frames: radius of the closing that fills holes in the body",
     .fallback = "3",
     .min = 0,
     .max = 64},
    {.name = "every",
     .value = "K",
     .help = "with --frames: use every K-th frame (the first, the K+1-th, ...)",
     .fallback = "1",
     .min = 1,
     .max = 1000000},
    {.name = "limit",
     .value = "N",
     .help = "with --frames: use at most N frames (after --every)",
     .default_note = "every frame",
     .min = 2,
     .max = 100000000},
    {.name = "color",
     .value = "RRGGBB",
     .help = "with --painted: the paint's colour, in hex",
     .fallback = "ff00ff"},
    {.name = "tolerance",
     .value = "N",
     .help = "with --painted: a pixel within N of the colour in every channel is body",
     .fallback = "40",
     .min = 0,
     .max = 255},
};

constexpr int mask_default(std::string_view option) {
  int v = 0;
  for (const OptionSpec& o : kMaskOptions) {
    if (o.name != option) continue;
    for (char c : o.fallback) v = v * 10 + (c - '0');
  }
  return v;
}
static_assert(mask_default("threshold") == nav::SelfMaskOptions{}.threshold);
static_assert(mask_default("open") == nav::SelfMaskOptions{}.open_radius);
static_assert(mask_default("close") == nav::SelfMaskOptions{}.close_radius);

constexpr OperandSpec kEvalOperands[] = {kModel, kScenes};
constexpr OptionSpec kEvalOptions[] = {
    kJson,
    kThreads,
    kLimit,
    {.name = "sectors-config",
     .value = "FILE",
     .help = "free-space options file; the camera and sector keys come from each scene",
     .default_note = "the built-in options"},
    kIsa,
    {.name = "truth",
     .value = "depth|labels|both",
     .help = "compute the sectors from the scene's exact depth or labels instead of the "
             "model's, to tell its errors from the free-space fusion's",
     .default_note = "the model's output"},
};

constexpr OperandSpec kCalibrateOperands[] = {
    kModel,
    {.name = "DIR",
     .help = "calibration panoramas: a scenegen folder's NNNNNN_rgb.png, or every PNG/JPEG of "
             "any folder (any size; resized to the model's input)"}};
constexpr OptionSpec kCalibrateOptions[] = {
    {.name = "out",
     .value = "RANGES.json",
     .help = "where to write the ranges, for tools/quantize.py",
     .required = true},
    kLimit,
    kThreads,
    {.name = "resize",
     .value = "bicubic|bilinear|area",
     .help = "filter that scales frames of another size to the model's input",
     .fallback = "bicubic"},
};

constexpr OptionSpec kRecordOptions[] = {
    {.name = "device", .value = "/dev/videoN", .help = "the V4L2 camera", .required = true},
    {.name = "frames",
     .value = "K",
     .help = "frames to record; Ctrl-C ends early with a complete file",
     .min = 1,
     .max = 1000000000,
     .required = true},
    {.name = "out", .value = "FILE", .help = "the recording to write", .required = true},
    {.name = "format",
     .value = "yuyv|nv12|rgb24|mjpeg",
     .help = "pixel format asked of the camera",
     .fallback = "yuyv"},
    {.name = "width",
     .value = "W",
     .help = "frame width asked of the camera",
     .fallback = "640",
     .min = 1,
     .max = 16384},
    {.name = "height",
     .value = "H",
     .help = "frame height asked of the camera",
     .fallback = "480",
     .min = 1,
     .max = 16384},
    {.name = "buffers",
     .value = "N",
     .help = "driver buffers",
     .fallback = "4",
     .min = 2,
     .max = V4l2Camera::kMaxBuffers},
};

constexpr OptionSpec kReplayOptions[] = {
    {.name = "out",
     .value = "OUTDIR",
     .help = "output folder (created): can.log, NNNNNN_overlay.png, latency.png, index.html",
     .required = true},
    {.name = "model",
     .value = "MODEL",
     .help = "the model file",
     .default_note = "the configuration's model.path, else models/room-lite-int8.safetensors"},
    {.name = "frames",
     .value = "DIR",
     .help = "folder of frames (images, with scene JSON where there is ground truth)",
     .fallback = "data/scenes"},
    {.name = "threads",
     .value = "N",
     .help = "engine threads, including the calling one",
     .default_note = "the configuration's model.threads, else 2",
     .min = 1,
     .max = 256},
    {.name = "config",
     .value = "FILE",
     .help = "daemon configuration: ISA, CAN ids and sector options (docs/CONFIG.md)",
     .default_note = "the built-in configuration"},
    {.name = "cloud",
     .value = "",
     .help = "also write each frame as a coloured point cloud, NNNNNN_cloud.ply (binary PLY, "
             "robot frame, the frame's mount and depth scale)"},
    kCloudColors,
};

constexpr OptionSpec kRunOptions[] = {
    {.name = "config",
     .value = "FILE",
     .help = "the daemon's configuration (docs/CONFIG.md)",
     .required = true},
    {.name = "check", .value = "", .help = "read and check the configuration, then exit"},
};

constexpr OperandSpec kInspectOperands[] = {kModel};
constexpr OptionSpec kInspectOptions[] = {
    kJson,
    {.name = "threads",
     .value = "N",
     .help = "threads the arena is planned for: each has its own FFT scratch",
     .fallback = "1",
     .min = 1,
     .max = 256},
    {.name = "isa",
     .value = "NAME",
     .help = "kernels the weight bytes are planned for: their packing differs",
     .default_note = kIsa.default_note},
};

constexpr OperandSpec kHelpOperands[] = {
    {.name = "COMMAND", .help = "the command to describe", .optional = true}};

constexpr CommandSpec kCommands[] = {
    {.name = "infer",
     .summary = "depth, logits and labels of one panorama",
     .operands = kInferOperands,
     .options = kInferOptions,
     .details = "Runs IMAGE, resized to the model's input, through the engine once and writes "
                "the outputs to DIR."},
    {.name = "bench",
     .summary = "time, MACs and memory per frame and per layer",
     .operands = kBenchOperands,
     .options = kBenchOptions,
     .details = "Times the engine on a fixed synthetic input."},
    {.name = "sectors",
     .summary = "free-space sectors of one depth map and label image",
     .operands = kSectorsOperands,
     .options = kSectorsOptions},
    {.name = "mask",
     .summary = "self mask: which pixels see the robot's own body (docs/SECTORS.md)",
     .options = kMaskOptions,
     .details = "Give --frames or --painted. With --frames, the pixels that stay the same while "
                "the robot moves and touch the bottom row are body (frames resized to --size as "
                "the daemon resizes them). With --painted, the pixels within --tolerance of "
                "--color are body, and each mask pixel is body where more than half of the "
                "image area it covers is."},
    {.name = "eval",
     .summary = "depth, semantic and sector accuracy on scenegen scenes",
     .operands = kEvalOperands,
     .options = kEvalOptions,
     .details = "Metrics as docs/EVAL.md defines them, against each scene's exact truth."},
    {.name = "calibrate",
     .summary = "int8 activation ranges of an fp32 model (for tools/quantize.py)",
     .operands = kCalibrateOperands,
     .options = kCalibrateOptions},
    {.name = "inspect",
     .summary = "what a model file holds: architecture, classes, size, cost, provenance",
     .operands = kInspectOperands,
     .options = kInspectOptions,
     .details = "MACs, arena and weight bytes are planned from the configuration (Engine::plan); "
                "no weights are packed."},
    {.name = "record",
     .summary = "raw recording of a V4L2 camera (docs/CAMERA.md)",
     .options = kRecordOptions},
    {.name = "replay",
     .summary = "frames through the daemon's path: summaries, can.log, overlays, index.html",
     .options = kReplayOptions},
    {.name = "run",
     .summary = "the daemon: camera -> inference -> sectors -> CAN",
     .options = kRunOptions},
    {.name = "version", .summary = "version, compiler, build type, features and kernels"},
    {.name = "help",
     .summary = "the commands, or one command's operands and options",
     .operands = kHelpOperands},
};

}  // namespace

std::span<const CommandSpec> command_specs() {
  return kCommands;
}

const CommandSpec* find_command_spec(std::string_view name) {
  for (const CommandSpec& c : kCommands) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

}  // namespace panonav::app
