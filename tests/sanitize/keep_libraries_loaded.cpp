// LD_PRELOADed by scripts/sanitize.sh into every sanitized process: dlclose() does
// nothing, so every library stays loaded to the process's exit.
//
// Why: the Vulkan loader unloads Mesa's drivers and layers at vkDestroyInstance, and
// lavapipe (libvulkan_lvp.so, Mesa 22.3) leaves two 56-byte blocks behind when it is
// unloaded (two callocs of one of its functions, at 0x776bb and 0x776df; seen in the
// CLI, track_run_test and face_landmarks_test). LeakSanitizer reports them at exit
// from an address whose library is gone, "<unknown module>", which no suppression
// can name. Kept loaded, Mesa's blocks stay reachable from its globals, as in any
// process that does not unload it; the engine itself is never dlopen()ed, so nothing
// of ours is hidden.
extern "C" int dlclose(void*) { return 0; }
