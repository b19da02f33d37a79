# Renderer tests (replaced by the renderer issue).
