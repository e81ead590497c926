// End-to-end: the page of `quadface serve` in Debian's headless Chromium, driven by playwright-core.
// The page loads; moving the t slider changes the image (and moving it back restores it exactly);
// a bad value typed into the t box shows the server's one-line error. A hand-made smile FDT
// (region translations) is written for the test, so the face visibly moves with t.
// With QUADFACE_E2E_SHOTS=DIR, screenshots of the page at t = 0, 1 and 1.5 are saved there.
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
let context = null;
const guard = setTimeout(() => {
  console.log("FAIL the e2e test ran longer than 180 s");
  process.exit(1);
}, 180000);

try {
  mkdirSync(join(work, "fdt"));
  writeFileSync(join(work, "fdt", "smile.json"), fdt("smile", {
    cheek_left: [0, 0.08], cheek_right: [0, 0.08],
    mouth_corner_left: [0.1, 0.08], mouth_corner_right: [-0.1, 0.08],
    upper_lip: [0, -0.02], lower_lip: [0, 0.02],
  }));
  server = await startServer(join(work, "fdt"));
  context = await chromium.launchPersistentContext(join(work, "profile"), {
    executablePath,
    headless: true,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
    viewport: { width: 1400, height: 900 },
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
  page.on("response", (r) => { if (new URL(r.url()).pathname === "/") pageHeaders = r.headers(); });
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

  await check("the page runs under its Content-Security-Policy, which forbids framing", async () => {
    const csp = pageHeaders["content-security-policy"] || "";
    assert(csp.includes("frame-ancestors 'none'") && csp.includes("default-src 'none'"),
      "policy sent: " + csp);
    assert(violations.length === 0, "violations: " + violations.join(" | "));
  });

  const shots = process.env.QUADFACE_E2E_SHOTS;
  if (shots) {
    mkdirSync(shots, { recursive: true });
    for (const t of [0, 1, 1.5]) {
      await setT(t);
      await page.waitForTimeout(200);
      await page.screenshot({ path: join(shots, `serve-smile-t${t}.png`), fullPage: true });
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
  rmSync(work, { recursive: true, force: true });
}

const passed = results.filter(([, ok]) => ok).length;
const failed = results.length - passed;
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
