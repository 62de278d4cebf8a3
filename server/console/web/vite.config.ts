// The page is served by rivermap-console from one folder, under any host: relative asset paths, no CDN.
import { defineConfig } from "vite";

export default defineConfig({
  base: "./",
  build: { target: "es2022", sourcemap: false, chunkSizeWarningLimit: 1024 },
});
