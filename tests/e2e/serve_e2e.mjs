// End-to-end: the page of `quadface serve` in Debian's headless Chromium, driven by playwright-core.
// The page loads; moving the t slider changes the image (and moving it back restores it exactly);
// a bad value typed into the t box shows the server's one-line error; the FAP bars grow with t on
// fixed scales from the server; a second expression starts at t2 = 1 and t2 is off without one;
// yaw goes to +-180; the page fits an 800 px window; it has a favicon; its status line says in
// words what renders, how long it took and what went wrong; no number reads "-0" (issue 18).
// Hand-made smile, surprise and sad FDTs (region translations) are written for the test, so the
// face visibly moves with t.
// With QUADFACE_E2E_SHOTS=DIR, screenshots of the page at 1280 and 800 px are saved there.
import { spawn } from "node:child_process";
import { mkdtempSync, mkdirSync, rmSync, writeFileSync } from "node:fs";
import { createRequire } from "node:module";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";

const arg = (name) => {
  const i = process.argv.indexOf("--" + name);
  if (i < 0 || i + 1 >= process.argv.length) throw new Error(`missing --${name}`);
  return process.argv[i + 1];
};
const quadface = resolve(arg("quadface"));
const { chromium } = createRequire(resolve(arg("modules"), "package.json"))("playwright-core");
const executablePath = arg("chromium");

const regions = ["forehead_left", "forehead_right", "brow_left", "brow_right",
  "upper_eyelid_left", "upper_eyelid_right", "lower_eyelid_left", "lower_eyelid_right",
  "cheek_left", "cheek_right", "mouth_corner_left", "mouth_corner_right", "nose", "upper_lip",
  "lower_lip", "chin"];
function fdt(expression, moves) {
  const out = { schema: "quadface.fdt", version: 1, expression,
    provenance: { method: "hand-made e2e test FDT (region translations)" }, regions: {} };
  for (const r of regions) {
    const [dx, dy] = moves[r] || [0, 0];
    out.regions[r] = { a1: 0, a2: 0, a3: 0, a4: 1, a5: 0, a6: dx,
                       b1: 0, b2: 0, b3: 0, b4: 0, b5: 1, b6: dy };
  }
  return JSON.stringify(out);
}

const results = [];
async function check(name, fn) {
  try {
    await fn();
    results.push([name, true]);
    console.log(`ok   ${name}`);
  } catch (e) {
    results.push([name, false]);
    console.log(`FAIL ${name}: ${e.message.split("\n")[0]}`);
  }
}
function assert(cond, message) {
  if (!cond) throw new Error(message);
}

function startServer(fdtDir) {
  return new Promise((resolve, reject) => {
    const child = spawn(quadface, ["serve", "--port", "0", "--fdt", fdtDir, "--quiet"],
      { stdio: ["ignore", "pipe", "pipe"] });
    let out = "";
    let err = "";
    const timer = setTimeout(() => reject(new Error("server did not start in 60 s: " + err)), 60000);
    child.stdout.on("data", (d) => {
      out += d;
      const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve({ child, url: m[0] });
      }
    });
    child.stderr.on("data", (d) => { err += d; });
    child.on("exit", (code) => {
      clearTimeout(timer);
      reject(new Error(`server exited with ${code}: ${err.trim()}`));
    });
  });
}

const work = mkdtempSync(join(tmpdir(), "quadface-e2e-"));
let server = null;
let extra = null;
let context = null;
const guard = setTimeout(() => {
  console.log("FAIL the e2e test ran longer than 280 s");
  process.exit(1);
}, 280000);

try {
  mkdirSync(join(work, "fdt"));
  writeFileSync(join(work, "fdt", "smile.json"), fdt("smile", {
    cheek_left: [0, 0.08], cheek_right: [0, 0.08],
    mouth_corner_left: [0.1, 0.08], mouth_corner_right: [-0.1, 0.08],
    upper_lip: [0, -0.02], lower_lip: [0, 0.02],
  }));
  writeFileSync(join(work, "fdt", "surprise.json"), fdt("surprise", {
    forehead_left: [0, 0.06], forehead_right: [0, 0.06], brow_left: [0, 0.12],
    brow_right: [0, 0.12], upper_eyelid_left: [0, 0.04], upper_eyelid_right: [0, 0.04],
    lower_lip: [0, -0.15], chin: [0, -0.2],
  }));
  // Corners down and in: FAPs of both signs, so that small t gives values that round to -0.
  writeFileSync(join(work, "fdt", "sad.json"), fdt("sad", {
    brow_left: [0.02, -0.04], brow_right: [-0.02, -0.04],
    mouth_corner_left: [-0.03, -0.08], mouth_corner_right: [0.03, -0.08], lower_lip: [0, 0.03],
  }));
  server = await startServer(join(work, "fdt"));
  context = await chromium.launchPersistentContext(join(work, "profile"), {
    executablePath,
    headless: true,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
    viewport: { width: 1280, height: 900 },
  });
  const page = context.pages()[0] || (await context.newPage());
  // The server's Content-Security-Policy (issue 18) must fit the page: Chromium reports every
  // blocked script, style, image or fetch on the console.
  const violations = [];
  page.on("console", (m) => {
    if (/Content Security Policy|Refused to/i.test(m.text())) violations.push(m.text());
  });
  page.on("pageerror", (e) => violations.push("page error: " + e.message));
  let pageHeaders = {};
  const missing = [];
  page.on("response", (r) => {
    if (new URL(r.url()).pathname === "/") pageHeaders = r.headers();
    if (r.status() === 404) missing.push(new URL(r.url()).pathname);
  });
  const frameNumber = () => page.$eval("#frame", (img) => Number(img.dataset.frame || 0));
  const waitFrameAfter = async (n, param) => {
    await page.waitForFunction(([previous, p]) => {
      const img = document.getElementById("frame");
      return Number(img.dataset.frame || 0) > previous &&
             (!p || (img.dataset.query || "").includes(p));
    }, [n, param], { timeout: 30000 });
  };
  const setT = async (value) => {
    const n = await frameNumber();
    await page.locator("#t").fill(String(value));
    await waitFrameAfter(n, "t=" + value);
  };
  const pick = async (id, value, param) => {
    const n = await frameNumber();
    await page.selectOption(id, value);
    await page.waitForFunction(([previous, p]) => {
      const img = document.getElementById("frame");
      const q = img.dataset.query || "";
      return Number(img.dataset.frame || 0) > previous && (p.startsWith("!") ? !q.includes(p.slice(1)) : q.includes(p));
    }, [n, param], { timeout: 30000 });
  };
  // The bar of each FAP: its width and left edge in % of its track.
  const bars = () => page.$$eval("#faps .bar-row", (rows) => Object.fromEntries(rows.map((r) => {
    const bar = r.querySelector(".bar");
    return [r.querySelector(".bar-name").textContent,
      { width: parseFloat(bar.style.width), left: parseFloat(bar.style.left),
        value: r.querySelector(".bar-value").textContent }];
  })));
  // Every element inside the window's width, nothing clipped: the page scrolls only downwards.
  const layoutProblems = () => page.evaluate(() => {
    const problems = [];
    const width = document.documentElement.clientWidth;
    if (document.documentElement.scrollWidth > width) {
      problems.push(`page is ${document.documentElement.scrollWidth} px wide in a ${width} px window`);
    }
    for (const el of document.body.querySelectorAll("*")) {
      const r = el.getBoundingClientRect();
      if (r.width === 0 || el.closest("[hidden]") || el.tagName === "OPTION" || el.tagName === "OPTGROUP") continue;
      if (r.right > width + 0.5 || r.left < -0.5) {
        problems.push(`${el.tagName.toLowerCase()}#${el.id}.${el.className} spans ${Math.round(r.left)}..${Math.round(r.right)}`);
      }
      if (el.scrollWidth > el.clientWidth + 1 && getComputedStyle(el).overflowX !== "visible") {
        problems.push(`${el.tagName.toLowerCase()}#${el.id}.${el.className} clips its content`);
      }
      if (el.classList.contains("bar-name") && el.scrollWidth > el.clientWidth + 1) {
        problems.push(`FAP name '${el.textContent}' is cut off`);
      }
    }
    const img = document.getElementById("frame").getBoundingClientRect();
    if (img.width < 300) problems.push(`the frame is only ${img.width} px wide`);
    return problems.slice(0, 8);
  });

  await check("the page loads with its pickers and a first frame", async () => {
    await page.goto(server.url + "?expr=smile");
    await page.waitForSelector("body[data-ready='1']", { timeout: 30000 });
    await waitFrameAfter(0, "expr=smile");
    const heads = await page.$$eval("#head option", (o) => o.map((x) => x.value));
    assert(heads.includes("makehuman"), "head picker lists makehuman: " + heads);
    const groups = await page.$$eval("#expr optgroup", (g) => g.map((x) => x.label));
    assert(groups.length === 3, "three groups (six, Whissell, Plutchik): " + groups);
    const bars = await page.$$eval("#faps .bar-row", (r) => r.length);
    assert(bars > 0, "FAP bar chart has bars");
    const check = await page.textContent("#check");
    assert(check.includes("smile") && check.includes("AU12"), "conformity of smile shown");
    assert(await page.isHidden("#error"), "no error at start");
  });

  await check("moving the t slider changes the image; moving it back restores it", async () => {
    await setT(1);
    const at1 = await page.locator("#frame").screenshot();
    await setT(0);
    const at0 = await page.locator("#frame").screenshot();
    await setT(1.5);
    const at15 = await page.locator("#frame").screenshot();
    assert(!at0.equals(at1), "t = 0 and t = 1 differ");
    assert(!at15.equals(at1), "t = 1.5 and t = 1 differ");
    await setT(1);
    const again = await page.locator("#frame").screenshot();
    assert(again.equals(at1), "t = 1 again gives the same frame");
    assert((await page.inputValue("#t-value")) === "1", "the t box follows the slider");
  });

  await check("a bad t value shows the server's error and keeps the last frame", async () => {
    const shown = () => page.$eval("#frame", (img) => img.src + " " + img.dataset.frame);
    const before = await shown();
    await page.locator("#t-value").fill("7");
    await page.waitForSelector("#error:not([hidden])", { timeout: 30000 });
    const text = await page.textContent("#error");
    assert(text.includes("t: 7 is out of range [0, 2]"), "error text: " + text);
    assert(await page.$eval("#t-value", (e) => e.classList.contains("bad")), "box marked bad");
    assert((await shown()) === before, "the last good frame stays");
    await page.locator("#t-value").fill("abc");
    await page.waitForFunction(() =>
      document.getElementById("error").textContent.includes("'abc' is not a decimal number"),
      null, { timeout: 30000 });
    const n = await frameNumber();
    await page.locator("#t-value").fill("0.5");
    await waitFrameAfter(n, "t=0.5");
    assert(await page.isHidden("#error"), "a good value clears the error");
  });

  await check("the FAP bars grow with t, each on its own fixed scale from the server", async () => {
    await setT(0.5);
    const half = await bars();
    await setT(1);
    const one = await bars();
    await setT(1.5);
    const more = await bars();
    const names = Object.keys(more);
    assert(names.length > 3, "bars: " + names.length);
    const grown = names.filter((n) => more[n].width > one[n].width + 1 && one[n].width > half[n].width + 1);
    assert(grown.length >= 3, "bars that grow from t = 0.5 to 1 to 1.5: " + grown.length + " of " + names.length);
    for (const n of names) {
      assert(more[n].width >= one[n].width - 0.01, `${n} shrank as t grew: ${one[n].width} -> ${more[n].width}`);
      // Linear in t on a fixed scale: twice t, twice the bar.
      assert(Math.abs(one[n].width - 2 * half[n].width) < 1, `${n}: ${half[n].width}% at 0.5, ${one[n].width}% at 1`);
    }
    const biggest = names.reduce((a, b) => (more[a].width >= more[b].width ? a : b));
    assert(more[biggest].width < 99, `at t = 1.5 no bar fills its track (t = 2 would): ${more[biggest].width}`);
  });

  await check("a second expression starts at t2 = 1, and t2 is off while none is picked", async () => {
    const off = () => page.$eval("#t2", (e) => e.disabled && document.getElementById("t2-value").disabled);
    assert(await off(), "t2 is disabled while the second expression is (none)");
    await setT(1);
    const alone = await page.locator("#frame").screenshot();
    await pick("#expr2", "surprise", "expr2=surprise");
    assert(!(await off()), "t2 can be moved once a second expression is picked");
    assert((await page.inputValue("#t2-value")) === "1", "t2 starts at 1: " + await page.inputValue("#t2-value"));
    const q = await page.$eval("#frame", (img) => img.dataset.query);
    assert(q.includes("t2=1"), "the frame asks for t2 = 1: " + q);
    const blended = await page.locator("#frame").screenshot();
    assert(!blended.equals(alone), "the blend looks different from smile alone");
    await pick("#expr2", "", "!expr2=");
    assert(await off(), "t2 is off again at (none)");
    const back = await page.locator("#frame").screenshot();
    assert(back.equals(alone), "without the second expression the frame is smile alone again");
  });

  await check("yaw goes from -180 to 180 degrees", async () => {
    const [min, max] = await page.$eval("#yaw", (e) => [e.min, e.max]);
    assert(min === "-180" && max === "180", `yaw slider ${min}..${max}`);
    const n = await frameNumber();
    await page.locator("#yaw").fill("180");
    await waitFrameAfter(n, "yaw=180");
    assert((await page.inputValue("#yaw-value")) === "180", "the yaw box follows");
    assert(await page.isHidden("#error"), "180 is accepted");
    const m = await frameNumber();
    await page.locator("#yaw").fill("0");
    await waitFrameAfter(m, "yaw=0");
  });

  await check("the status line says in words what renders, how long it took, and what failed", async () => {
    await setT(1.5);
    const shown = await page.textContent("#status");
    assert(/^Showing smile at t = 1\.50\. This frame took \d+ ms/.test(shown), "after a frame: " + shown);
    assert(!/PNG|render \d/.test(shown), "no jargon: " + shown);
    // While a frame is on its way (held back here), the line says which.
    await page.route("**/api/render?*", async (route) => {
      await new Promise((r) => setTimeout(r, 1500));
      await route.continue();
    });
    const n = await frameNumber();
    await page.locator("#t").fill("0.7");
    await page.waitForFunction(() => document.getElementById("status").textContent.startsWith("Rendering"),
      null, { timeout: 5000 });
    const rendering = await page.textContent("#status");
    assert(rendering.startsWith("Rendering smile at t = 0.70"), "while rendering: " + rendering);
    await waitFrameAfter(n, "t=0.7");
    await page.unroute("**/api/render?*");
    // A busy server is said so, and the page asks again by itself.
    let refused = 0;
    await page.route("**/api/render?*", async (route) => {
      if (refused++ === 0) {
        await route.fulfill({ status: 503, headers: { "Retry-After": "1" }, body: "busy\n" });
      } else {
        await route.continue();
      }
    });
    const m = await frameNumber();
    await page.locator("#t").fill("0.8");
    await page.waitForFunction(() => document.getElementById("status").textContent.includes("busy"),
      null, { timeout: 5000 });
    await waitFrameAfter(m, "t=0.8");
    await page.unroute("**/api/render?*");
    assert(refused >= 2, "asked again after the 503");
    await page.locator("#t-value").fill("7");
    await page.waitForFunction(() => document.getElementById("status").textContent.startsWith("Not rendered"),
      null, { timeout: 30000 });
    const failed = await page.textContent("#status");
    assert(/the t value marked in red was refused/.test(failed), "after a bad value: " + failed);
    await setT(1);
  });

  await check("no number on the page reads -0", async () => {
    const minusZero = /(^|[^\w.])[-\u2212]0(\.0+)?(?![\d.])/;
    await pick("#expr", "sad", "expr=sad");
    for (const t of [0.002, 0.01, 0.02, 0]) {
      // Typed: the slider's 0.01 steps would snap 0.002 to 0.
      const n = await frameNumber();
      await page.locator("#t-value").fill(String(t));
      await waitFrameAfter(n, "t=" + t);
      const text = await page.evaluate(() => document.body.innerText);
      const hit = minusZero.exec(text);
      assert(!hit, `t = ${t}: "${hit && text.slice(Math.max(0, hit.index - 30), hit.index + 10)}"`);
    }
    const values = Object.values(await bars()).map((b) => b.value);
    assert(values.length > 0, "bars shown");
    await pick("#expr", "smile", "expr=smile");
    await setT(1);
  });

  await check("the page has its own favicon, and nothing it asks for is missing", async () => {
    const href = await page.$eval("link[rel=icon]", (l) => l.href);
    const icon = await page.request.get(href);
    assert(icon.status() === 200 && icon.headers()["content-type"] === "image/svg+xml",
      `${href}: ${icon.status()} ${icon.headers()["content-type"]}`);
    assert((await icon.text()).includes("<svg"), "an SVG");
    const ico = await page.request.get(server.url + "favicon.ico");
    assert(ico.status() === 200, "/favicon.ico (what browsers ask for unasked): " + ico.status());
    assert(missing.length === 0, "404s while the page ran: " + missing.join(", "));
  });

  await check("the page fits a 1280 px and an 800 px window: no sideways scroll, nothing cut off", async () => {
    for (const width of [1280, 800]) {
      await page.setViewportSize({ width, height: 900 });
      await page.waitForTimeout(300);
      const problems = await layoutProblems();
      assert(problems.length === 0, `${width} px: ` + problems.join("; "));
    }
    await page.setViewportSize({ width: 1280, height: 900 });
  });

  await check("the page runs under its Content-Security-Policy, which forbids framing", async () => {
    const csp = pageHeaders["content-security-policy"] || "";
    assert(csp.includes("frame-ancestors 'none'") && csp.includes("default-src 'none'"),
      "policy sent: " + csp);
    assert(violations.length === 0, "violations: " + violations.join(" | "));
  });

  // Screenshots for people to look at: of this test's FDTs, or of QUADFACE_E2E_SHOTS_FDT (e.g.
  // scenes/fdt) on a second server.
  const shots = process.env.QUADFACE_E2E_SHOTS;
  if (shots) {
    mkdirSync(shots, { recursive: true });
    let shown = server;
    if (process.env.QUADFACE_E2E_SHOTS_FDT) {
      shown = await startServer(resolve(process.env.QUADFACE_E2E_SHOTS_FDT));
      extra = shown;
    }
    await page.goto(shown.url + "?expr=smile");
    await page.waitForSelector("body[data-ready='1']", { timeout: 30000 });
    await waitFrameAfter(0, "expr=smile");
    await setT(1.2);
    await pick("#expr2", "surprise", "expr2=surprise");
    const n = await frameNumber();
    await page.locator("#yaw").fill("20");
    await waitFrameAfter(n, "yaw=20");
    await page.locator("#yaw").blur();
    for (const width of [1280, 800]) {
      await page.setViewportSize({ width, height: 900 });
      await page.waitForTimeout(300);
      await page.screenshot({ path: join(shots, `serve-${width}.png`), fullPage: true });
    }
    console.log("screenshots in " + shots);
  }
} catch (e) {
  results.push(["setup", false]);
  console.log("FAIL setup: " + e.message);
} finally {
  clearTimeout(guard);
  if (context) await context.close().catch(() => {});
  if (server) server.child.kill("SIGINT");
  if (extra) extra.child.kill("SIGINT");
  rmSync(work, { recursive: true, force: true });
}

const passed = results.filter(([, ok]) => ok).length;
const failed = results.length - passed;
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
