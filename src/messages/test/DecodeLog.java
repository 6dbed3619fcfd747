// Test of the lcm-spy jar: decodes every event of an LCM log with the Java classes lcm-gen
// made from lcm/*.lcm. Each constructor checks the type's fingerprint, so a message the C++
// side encoded decodes here only if both sides were generated from the same types.
//   java -cp lcm.jar:goalkeeper-lcm.jar:. DecodeLog LOG
import java.io.DataInputStream;
import java.io.ByteArrayInputStream;
import java.io.EOFException;
import lcm.logging.Log;

public class DecodeLog {
  public static void main(String[] args) throws Exception {
    Log log = new Log(args[0], "r");
    // lcm-spy's own lookup: every class on the classpath, by fingerprint.
    lcm.spy.LCMTypeDatabase spy = new lcm.spy.LCMTypeDatabase();
    int decoded = 0;
    int spied = 0;
    while (true) {
      Log.Event e;
      try {
        e = log.readNext();
      } catch (EOFException end) {
        break;
      }
      long fingerprint = new DataInputStream(new ByteArrayInputStream(e.data)).readLong();
      Class<?> found = spy.getClassByFingerprint(fingerprint);
      if (found != null) {
        ++spied;
        System.out.println("lcm-spy sees " + e.channel + " as " + found.getName());
      }
      DataInputStream in = new DataInputStream(new ByteArrayInputStream(e.data));
      switch (e.channel) {
        case "GK_DETECTIONS": {
          gklcm.detections_t m = new gklcm.detections_t(in);
          System.out.println("GK_DETECTIONS camera " + m.camera + " balls " + m.num_balls);
          break;
        }
        case "GK_FRAMES": {
          gklcm.rgbd_frame_t m = new gklcm.rgbd_frame_t(in);
          System.out.println("GK_FRAMES " + m.color_intrinsics.width + "x" + m.color_intrinsics.height);
          break;
        }
        case "GK_PLAN": new gklcm.arm_plan_t(in); System.out.println("GK_PLAN"); break;
        case "GK_WORLD": {
          gklcm.world_state_t m = new gklcm.world_state_t(in);
          System.out.println("GK_WORLD balls " + m.num_balls);
          break;
        }
        case "GK_ARM_STATUS": new gklcm.arm_status_t(in); System.out.println("GK_ARM_STATUS"); break;
        case "GK_CALIBRATION": {
          gklcm.calibration_t m = new gklcm.calibration_t(in);
          System.out.println("GK_CALIBRATION camera " + m.camera);
          break;
        }
        default: throw new Exception("unknown channel " + e.channel);
      }
      ++decoded;
    }
    System.out.println("decoded " + decoded + " messages, " + spied + " found by lcm-spy's type database");
  }
}
