/**
 * Typed events for the page's long-lived jobs (the camera pipeline, the live gesture reader):
 * `on` returns the unsubscribe; listeners added or removed while an event is delivered take
 * effect from the next one.
 */
export class EventHub<E> {
  private readonly listeners: { [K in keyof E]?: Set<(e: E[K]) => void> } = {};

  on<K extends keyof E>(event: K, fn: (e: E[K]) => void): () => void {
    let set = this.listeners[event];
    if (!set) { set = new Set(); this.listeners[event] = set; }
    set.add(fn);
    return () => { set.delete(fn); };
  }

  emit<K extends keyof E>(event: K, e: E[K]): void {
    const set = this.listeners[event];
    if (set) for (const fn of [...set]) fn(e);
  }
}
