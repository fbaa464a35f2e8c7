"""Image-text reward models ("scorers"): the interface and registry (`base`), OpenCLIP (`openclip`),
and the project's own offline model (`humanoid_clip`)."""
