// Must not compile: tests/typescript.sh shows with it that the check's types can fail. The
// summary operation's answer has no columns, and a query option it does not take is refused.

import createClient from "openapi-fetch";
import type { paths } from "./generated/schema.js";

const client = createClient<paths, "application/json">({ baseUrl: "http://127.0.0.1:8080" });
const { data } = await client.POST("/v1/trajectories/summary", {
  params: { query: { view: "summary" } },
  body: { vehicle: { id: "honda-accord-1998" } },
});
console.log(data?.speed_kmh);
