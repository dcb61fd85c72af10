#include "shallowbox/core/waveform.hpp"

namespace shallowbox {

std::string_view to_string(WaveformKind kind) {
  switch (kind) {
    case WaveformKind::sine: return "sine";
    case WaveformKind::biparabolic: return "biparabolic";
  }
  return "?";
}

Waveform make_waveform(WaveformKind kind, double amplitude) {
  if (kind == WaveformKind::sine) return SineDrive(amplitude);
  return BiparabolicDrive(amplitude);
}

}  // namespace shallowbox
