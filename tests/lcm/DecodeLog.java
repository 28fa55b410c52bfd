// Reads an LCM log with the Java types of haystack_msgs.jar, as lcm-spy does: each message's
// fingerprint must match the C++ publisher's, or the constructor throws.

import haystack_msgs.needle_state_t;
import haystack_msgs.surface_init_t;
import java.io.EOFException;
import lcm.logging.Log;

public class DecodeLog {
  public static void main(String[] args) throws Exception {
    Log log = new Log(args[0], "r");
    int needles = 0;
    int inits = 0;
    while (true) {
      Log.Event event;
      try {
        event = log.readNext();
      } catch (EOFException end) {
        break;
      }
      if (event.channel.equals("HAYSTACK_NEEDLE")) {
        needle_state_t m = new needle_state_t(event.data);
        ++needles;
        System.out.println("needle step " + m.step + " frames " + m.num_frames + " status "
            + m.status_name);
      } else if (event.channel.equals("HAYSTACK_SURFACE_INIT")) {
        surface_init_t m = new surface_init_t(event.data);
        ++inits;
        System.out.println("surface " + m.name + " triangles " + m.num_triangles);
      }
    }
    System.out.println("needle states " + needles + ", surface inits " + inits);
  }
}
