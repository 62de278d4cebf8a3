// The console's HTTP API and WebSocket, seen from the page. The access token, when the console asks one, came
// in the page's URL and is now a cookie the browser sends with each of these requests.
import type { LiveMessage } from "./types";

export async function getJson<T>(path: string): Promise<T> {
  const response = await fetch(path, { cache: "no-store" });
  if (!response.ok) throw new Error(`${path}: HTTP ${response.status}`);
  return (await response.json()) as T;
}

/// Opens /ws and keeps it open: on a close it waits a second and connects again, calling onOpen each time
/// (the page then loads a fresh snapshot, since the live messages only carry what changed).
export function connectLive(onMessage: (message: LiveMessage) => void, onOpen: () => void, onClose: () => void): void {
  const url = new URL("ws", window.location.href);
  url.protocol = url.protocol === "https:" ? "wss:" : "ws:";
  url.search = "";
  const socket = new WebSocket(url);
  socket.onopen = onOpen;
  socket.onmessage = (event) => onMessage(JSON.parse(event.data as string) as LiveMessage);
  socket.onclose = () => {
    onClose();
    window.setTimeout(() => connectLive(onMessage, onOpen, onClose), 1000);
  };
}
