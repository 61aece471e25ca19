/* Preloaded into the sanitizer test run by .ci/run: dlclose does nothing. The OpenCL and Vulkan
 * ICD loaders and GL's dispatch library unload their drivers before LeakSanitizer checks at exit,
 * so the drivers' own leaks show as "<unknown module>" frames that no suppression can name; kept
 * loaded, their frames carry the library's name and .ci/lsan.supp matches exactly those. */
int dlclose(void *handle) {
    (void)handle;
    return 0;
}
