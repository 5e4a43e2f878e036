/* LD_PRELOADed for the viewer's leak check (tools/check-sanitizers.sh): a
 * dlclose that keeps every library loaded. Mesa unloads its driver (and
 * with it LLVM) at exit, before LeakSanitizer looks; the stacks of what they
 * leaked then point into "<unknown module>", which no suppression in
 * lsan.supp can match, and a real leak of ours could hide among them. With
 * the libraries still mapped every frame has its module name. */
int dlclose(void* handle) {
    (void)handle;
    return 0;
}
