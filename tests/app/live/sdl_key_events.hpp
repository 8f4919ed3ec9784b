#pragma once
// Key events pushed into SDL's queue as a keyboard's arrive, for the live window's in-process
// tests and benchmark (SDL's video must be initialised: a live device's window does it).
#include <SDL.h>

namespace sensei::testing {

inline void push_key(SDL_Scancode code, bool down) {
  SDL_Event e{};
  e.type = down ? SDL_KEYDOWN : SDL_KEYUP;
  e.key.state = down ? SDL_PRESSED : SDL_RELEASED;
  e.key.keysym.scancode = code;
  e.key.keysym.sym = SDL_GetKeyFromScancode(code);
  SDL_PushEvent(&e);
}

}  // namespace sensei::testing
