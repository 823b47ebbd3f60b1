/*
 * Service worker: the app's own files are cached at install so the page opens offline after
 * the first visit, and every response it serves carries the cross-origin isolation headers
 * (COOP/COEP), so hosts that cannot set headers (GitHub Pages) still get the fast shared-memory
 * path from the second visit on. It never touches other origins.
 *
 * The build (vite.config.ts, plugin "pp-precache") replaces the manifest below with the list
 * of built files and a version; a new build therefore installs a new worker and cache.
 */
const MANIFEST = self.__PRECACHE__ || { version: 'dev', files: [] };
const CACHE = `pp-${MANIFEST.version}`;
const SCOPE = new URL(self.registration.scope);
/**
 * How a request finds its cached response: by URL alone. Servers that answer CORS requests
 * (vite preview, many CDNs) add `Vary: Origin`; the page's `crossorigin` script and stylesheet
 * send an Origin header that the install requests did not, so a Vary-respecting lookup misses
 * exactly those two files and the page stays blank offline. Built files have content hashes,
 * so a query string never picks a different file either.
 */
const MATCH = { ignoreVary: true, ignoreSearch: true };

self.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    await cache.addAll(MANIFEST.files.map((f) => new Request(new URL(f, SCOPE).href, { cache: 'reload' })));
    await self.skipWaiting();
  })());
});

self.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    for (const key of await caches.keys()) if (key.startsWith('pp-') && key !== CACHE) await caches.delete(key);
    await self.clients.claim();
  })());
});

function isolated(res) {
  if (!res || res.status === 0 || res.type === 'opaque' || res.type === 'opaqueredirect') return res;
  const headers = new Headers(res.headers);
  headers.set('Cross-Origin-Opener-Policy', 'same-origin');
  headers.set('Cross-Origin-Embedder-Policy', 'require-corp');
  headers.set('Cross-Origin-Resource-Policy', 'same-origin');
  return new Response(res.body, { status: res.status, statusText: res.statusText, headers });
}

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET') return;
  const url = new URL(req.url);
  if (url.origin !== self.location.origin) return;
  if (req.mode === 'navigate') {
    // The page itself: the network when there is one (a new version shows at once), else the cache.
    event.respondWith((async () => {
      try {
        const res = await fetch(req);
        if (res.ok) (await caches.open(CACHE)).put(new URL('index.html', SCOPE).href, res.clone());
        return isolated(res);
      } catch {
        const cached = await caches.match(new URL('index.html', SCOPE).href, MATCH);
        return isolated(cached || new Response('offline', { status: 503 }));
      }
    })());
    return;
  }
  // Built files have content hashes: the cache first, the network for anything new (kept too).
  event.respondWith((async () => {
    const cached = await caches.match(req.url, MATCH);
    if (cached) return isolated(cached);
    const res = await fetch(req);
    if (res.ok && url.pathname.startsWith(SCOPE.pathname)) (await caches.open(CACHE)).put(req, res.clone());
    return isolated(res);
  })());
});
